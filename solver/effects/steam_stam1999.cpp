// Steam (effect "steam"): the air over the tea as a grid (effects/air_grid.h, after Stam 1999 and Fedkiw,
// Stam & Jensen 2001) that the tea and the solids drive, at its own rate. Each air step:
//
//   1. the solids: the static ones were marked once (a cell is solid where its centre lies within half a
//      cell of one, so the pot's 2 mm wall still closes the grid); moving ones are marked again with
//      their velocity, so the tilting pot pushes the air
//   2. the tea: the air of a cell with particles is dragged towards their mean velocity, fully where they
//      fill half the cell (the falling stream entrains the air). The tea is not a wall to the air: as
//      walls, cells the tea moves into squeeze the air between them, which no projection can make
//      divergence-free, and the transport then piles vapour and heat into the squeezed cells.
//   3. the exchange with the tea, which the heat effect hands over to this one: each particle with a free
//      surface (its "surface_area", from heat) exchanges with the air of its cell (the open cell next to
//      it when a solid fills it) by heat's convection and evaporation over the air step, from the cell's own
//      temperature and vapour, and never past equilibrium with it (a cell that many particles feed, or
//      one sealed in a spout, is filled up to the particle's temperature and saturation, no further);
//      the particle loses the heat and the latent heat, the cell gains the heat and the vapour. Beyond the
//      grid the room's air takes it (and the vapour has left the grid).
//   4. the grid's step: buoyancy, projection, transport, condensation into mist
//
// The heat effect must be listed before steam: its temperatures and surface areas drive the exchange. The
// grid covers the still solids, the blocks and the emitters over the keyframed poses (regionOf), padded
// by `margin` on every side, with `rise` above the still solids.
#include <algorithm>
#include <cmath>

#include "colliders/collider.h"
#include "core/assert.h"
#include "effects/air_grid.h"
#include "effects/effect.h"
#include "effects/heat_cleary1999.h"
#include "effects/moist_air.h"
#include "effects/own_clock.h"
#include "io/byte_stream.h"
#include "sph/air_field.h"

namespace sph {
namespace {

/// Steam's parameters, in the registry's order.
struct SteamParams {
  float cell, interval, rise, margin, vorticity, noise, noiseScale;
};

/// The largest grid steam builds; beyond it the scene is told to raise `cell`.
constexpr std::size_t kMaxCells = 4'000'000;

class SteamStam1999 final : public Effect {
 public:
  SteamStam1999(const SteamParams& inP, const EffectSetup& inSetup, HeatCleary1999& ioHeat, Vec3 inOrigin, int inNx,
                int inNy, int inNz)
      : m_p(inP),
        m_heat(ioHeat),
        m_store(inSetup.store),
        m_grid(inOrigin, inNx, inNy, inNz, inP.cell,
               AirGrid::Params{inSetup.scene.air.temperature, inSetup.scene.air.humidity, inSetup.scene.gravity,
                               inP.vorticity, inP.noise, inP.noiseScale, 60}),
        m_particleVolume(inSetup.scene.fluid.spacing * inSetup.scene.fluid.spacing * inSetup.scene.fluid.spacing) {
    m_heat.handAirToSteam();
    // Static solids once; moving ones are found again every air step, within their bounding spheres.
    AirField& f = m_grid.field();
    std::vector<uint8_t> solid(f.cells(), 0);
    const float near = 0.5f * f.cell;
    const std::vector<ColliderDesc>& colliders = inSetup.scene.colliders;
    for (std::size_t b = 0; b < inSetup.prims.size() && b < colliders.size(); ++b) {
      const Primitive& p = inSetup.prims[b];
      if (colliders[b].motion.active()) {
        const Vec3 lo = p.mesh->lo(), hi = p.mesh->hi();
        m_moving.push_back({b, (lo + hi) * 0.5f, 0.5f * length(hi - lo)});
        continue;
      }
      for (int k = 0; k < f.nz; ++k)
        for (int j = 0; j < f.ny; ++j)
          for (int i = 0; i < f.nx; ++i) {
            const Vec3 c = f.centre(i, j, k);
            if (p.distanceOnly(c.x, c.y, c.z) < near) solid[f.index(i, j, k)] = 1;
          }
    }
    m_grid.setStatic(solid);
    m_grid.resetBoundary();
  }

  const char* type() const override { return "steam"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  const AirField* airField() const override { return &m_grid.field(); }
  void apply(const EffectContext& inCtx) override {
    double elapsed = 0.0;
    if (!m_clock.due(inCtx.time, m_p.interval, elapsed)) return;
    m_grid.resetBoundary();
    markMovingSolids(inCtx);
    markTea(inCtx);
    exchange(inCtx, elapsed);
    m_grid.step(inCtx.pool, static_cast<float>(elapsed), inCtx.time);
  }

  std::vector<uint8_t> state() const override {
    ByteWriter w;
    w.bytes().reserve(sizeof(double) + m_grid.saveSize());  // one allocation for the grid's arrays
    w.put(m_clock.last());
    m_grid.save(w);
    return w.bytes();
  }
  bool validState(std::span<const uint8_t> inBytes) const override {
    ByteReader r(inBytes);
    double last;
    AirGrid copy = m_grid;
    return r.get(last) && std::isfinite(last) && copy.load(r) && r.remaining() == 0;
  }
  void setState(std::span<const uint8_t> inBytes) override {
    ByteReader r(inBytes);
    double last = -1.0;
    r.get(last);
    m_clock.setLast(last);
    m_grid.load(r);
  }

 private:
  struct Moving {
    std::size_t collider;
    Vec3 localCentre;
    float radius;
  };

  void markMovingSolids(const EffectContext& inCtx) {
    AirField& f = m_grid.field();
    const float near = 0.5f * f.cell, inv = 1.0f / f.cell;
    for (const Moving& m : m_moving) {
      const Primitive& p = inCtx.prims[m.collider];
      const Vec3 c = p.origin + p.toWorld(m.localCentre), lo = p.mesh->lo(), hi = p.mesh->hi();
      const float r = m.radius + near;
      auto range = [&](float inLo, float inHi, float inO, int inN, int& outA, int& outB) {
        outA = std::max(0, static_cast<int>(std::floor((inLo - inO) * inv)));
        outB = std::min(inN - 1, static_cast<int>(std::floor((inHi - inO) * inv)));
      };
      int i0, i1, j0, j1, k0, k1;
      range(c.x - r, c.x + r, f.origin.x, f.nx, i0, i1);
      range(c.y - r, c.y + r, f.origin.y, f.ny, j0, j1);
      range(c.z - r, c.z + r, f.origin.z, f.nz, k0, k1);
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const Vec3 x = f.centre(i, j, k);
            // Outside the distance field's own box the solid is farther than its band: not this cell.
            const Vec3 l = p.toLocal(x.x, x.y, x.z);
            if (l.x < lo.x || l.y < lo.y || l.z < lo.z || l.x > hi.x || l.y > hi.y || l.z > hi.z) continue;
            // distanceNear: a table lookup for the many cells far from the surface, a sample for the rest.
            Vec3 n;
            if (p.mesh->distanceNear(l, near, n) < near) m_grid.setBoundary(f.index(i, j, k), p.velocityAt(x));
          }
    }
  }

  void markTea(const EffectContext& inCtx) {
    AirField& f = m_grid.field();
    const FluidView& v = inCtx.view;
    const std::size_t cells = f.cells();
    m_count.assign(cells, 0);
    m_velocity.assign(3 * cells, 0.0f);
    m_cellOf.resize(v.n);
    const float inv = 1.0f / f.cell;
    for (uint32_t i = 0; i < v.n; ++i) {
      const float x = (v.x[i] - f.origin.x) * inv, y = (v.y[i] - f.origin.y) * inv, z = (v.z[i] - f.origin.z) * inv;
      const bool inside = x >= 0.0f && y >= 0.0f && z >= 0.0f && x < float(f.nx) && y < float(f.ny) && z < float(f.nz);
      m_cellOf[i] = inside ? static_cast<uint32_t>(f.index(int(x), int(y), int(z))) : UINT32_MAX;
      if (!inside) continue;
      const uint32_t c = m_cellOf[i];
      ++m_count[c];
      m_velocity[3 * c] += v.vx[i], m_velocity[3 * c + 1] += v.vy[i], m_velocity[3 * c + 2] += v.vz[i];
    }
    const float cellVolume = f.cell * f.cell * f.cell;
    for (std::size_t c = 0; c < cells; ++c) {
      if (m_count[c] == 0) continue;
      const float invN = 1.0f / float(m_count[c]);
      const Vec3 mean{m_velocity[3 * c] * invN, m_velocity[3 * c + 1] * invN, m_velocity[3 * c + 2] * invN};
      const float fill = float(m_count[c]) * m_particleVolume / cellVolume;
      if (f.solid[c]) continue;  // a solid's own velocity wins
      m_grid.addDrag(c, mean, std::min(1.0f, 2.0f * fill));
    }
  }

  /// The tea's exchange with the air over an air step of inDt (stage 3 above).
  void exchange(const EffectContext& inCtx, double inDt) {
    AirField& f = m_grid.field();
    const FluidView& v = inCtx.view;
    float* temp = m_store.floats(m_heat.temperatureColumn());
    const float* area = m_store.floats(m_heat.areaColumn());
    const HeatCleary1999::Params& hp = m_heat.params();
    const float hc = hp.convection, hm = hp.evaporation * moist_air::massTransferCoefficient(hp.convection);
    const float room = m_grid.params().roomTemperature, ambient = m_grid.ambientVapour();
    const double volume = double(f.cell) * f.cell * f.cell;
    const double airHeat = double(moist_air::kAirDensity) * moist_air::kAirHeatCapacity * volume;  // [J/K]
    for (uint32_t i = 0; i < v.n; ++i) {
      if (!(area[i] > 0.0f)) continue;
      const std::size_t c = m_cellOf[i] == UINT32_MAX ? AirGrid::kNoCell : m_grid.openCellNear(m_cellOf[i]);
      const float ta = c == AirGrid::kNoCell ? room : f.temperature[c];
      const float va = c == AirGrid::kNoCell ? ambient : ambient + f.vapour[c];
      const float ti = temp[i];
      double q = double(hc) * area[i] * (ti - ta) * inDt;
      double m = std::max(0.0, double(hm) * area[i] * (moist_air::saturationDensity(ti) - va) * inDt);
      if (c != AirGrid::kNoCell) {
        // No further than equilibrium with the cell: its air at the particle's temperature, its vapour at
        // the particle's saturation.
        const double qMax = (ti - ta) * airHeat;
        q = qMax >= 0.0 ? std::min(q, qMax) : std::max(q, qMax);
        m = std::min(m, std::max(0.0, (moist_air::saturationDensity(ti) - va) * volume));
        m_grid.deposit(c, m, q);
      } else {
        f.leftGrid += m;
      }
      f.released += m;
      temp[i] -= static_cast<float>((q + moist_air::latentHeat(ti) * m) / (double(v.m[i]) * hp.heatCapacity));
    }
  }

  SteamParams m_p;
  HeatCleary1999& m_heat;
  ParticleStore& m_store;
  AirGrid m_grid;
  float m_particleVolume;
  std::vector<Moving> m_moving;
  std::vector<uint32_t> m_count, m_cellOf;
  std::vector<float> m_velocity;
  OwnClock m_clock;  ///< state
};

/// The box steam covers: the still solids (the cup) and the blocks, and the emitters over the scene's
/// keyframed poses (where the stream starts), padded by margin, with rise above the still solids. A moving
/// body (the pot) is an obstacle within it but does not size it: its tilt would double the grid.
void regionOf(const EffectSetup& inSetup, const SteamParams& inP, Vec3& outLo, Vec3& outHi) {
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  auto grow = [&](Vec3 inP) {
    lo = {std::min(lo.x, inP.x), std::min(lo.y, inP.y), std::min(lo.z, inP.z)};
    hi = {std::max(hi.x, inP.x), std::max(hi.y, inP.y), std::max(hi.z, inP.z)};
  };
  const SceneDesc& s = inSetup.scene;
  for (std::size_t b = 0; b < inSetup.prims.size() && b < s.colliders.size(); ++b) {
    const Primitive& p = inSetup.prims[b];
    if (s.colliders[b].motion.active()) continue;
    switch (p.kind) {
      case Primitive::Kind::Mesh: {
        Vec3 a{1e30f, 1e30f, 1e30f}, c{-1e30f, -1e30f, -1e30f};
        for (const Vec3& q : p.surface->positions) {
          const Vec3 w = p.origin + p.toWorld(q);
          a = {std::min(a.x, w.x), std::min(a.y, w.y), std::min(a.z, w.z)};
          c = {std::max(c.x, w.x), std::max(c.y, w.y), std::max(c.z, w.z)};
        }
        grow(a), grow(c);
        break;
      }
      case Primitive::Kind::Ball:
        grow(p.ballCentre - Vec3{p.ballRadius, p.ballRadius, p.ballRadius});
        grow(p.ballCentre + Vec3{p.ballRadius, p.ballRadius, p.ballRadius});
        break;
      case Primitive::Kind::OpenBox:
        grow(p.boxMin), grow(p.boxMax);
        break;
      case Primitive::Kind::HalfSpace:
        break;  // unbounded: the others bound the region
    }
  }
  for (const BlockDesc& b : s.blocks) grow(b.min), grow(b.max);
  const float stillTop = hi.z;
  for (const EmitterDesc& e : s.emitters) {
    if (e.collider < 0) {
      grow(e.position);
      continue;
    }
    Primitive p = inSetup.prims[e.collider];
    std::vector<double> times{0.0};
    for (const auto& key : s.colliders[e.collider].motion.keys) times.push_back(key.first);
    for (double t : times) {
      movePrimitive(p, s.colliders[e.collider], t);
      grow(p.origin + p.rx * e.position.x + p.ry * e.position.y + p.rz * e.position.z);
    }
  }
  const float m = inP.margin;
  outLo = lo - Vec3{m, m, m};
  outHi = hi + Vec3{m, m, m};
  if (stillTop > -1e29f) outHi.z = std::max(outHi.z, stillTop + inP.rise);
}

}  // namespace

Result<std::unique_ptr<Effect>> makeSteamStam1999(const std::vector<float>& inValues, const EffectSetup& inSetup) {
  const SteamParams p{inValues.at(0), inValues.at(1), inValues.at(2), inValues.at(3),
                      inValues.at(4), inValues.at(5), inValues.at(6)};
  HeatCleary1999* heat = nullptr;
  for (const auto& e : inSetup.earlier)
    if (std::string_view(e->type()) == "heat") heat = static_cast<HeatCleary1999*>(e.get());
  SPH_ASSERT(heat != nullptr);  // createEffect checked the registry's `after`
  Vec3 lo, hi;
  regionOf(inSetup, p, lo, hi);
  if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z))
    return Errors{"steam has no region: the scene has no bounded solid or block to put its air grid around"};
  const Vec3 e = hi - lo;
  // At least two cells per axis: the grid's interpolation needs a cell and its neighbour.
  const double nx = std::max(2.0, std::ceil(double(e.x) / p.cell)), ny = std::max(2.0, std::ceil(double(e.y) / p.cell)),
               nz = std::max(2.0, std::ceil(double(e.z) / p.cell));
  if (nx * ny * nz > double(kMaxCells))
    return Errors{"steam's grid over the scene's solids would have " + std::to_string(static_cast<long long>(nx * ny * nz)) +
                  " cells (limit " + std::to_string(kMaxCells) + "); raise its cell (now " + std::to_string(p.cell) +
                  " m) or lower margin and rise"};
  return std::unique_ptr<Effect>(
      std::make_unique<SteamStam1999>(p, inSetup, *heat, lo, static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz)));
}

}  // namespace sph
