// World construction, statistics and hashing. The step itself is in step.cpp.
#include "sph/world.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "kernels/lattice_sum.h"

namespace sph {

World::World(const SceneDesc& inScene, int inThreads) : m_scene(inScene), m_pool(inThreads) {}
World::~World() = default;

Result<std::unique_ptr<World>> World::create(const SceneDesc& inScene, int inThreads) {
  std::unique_ptr<World> w(new World(inScene, inThreads));
  Errors errors;
  if (const char* cpu = simd::checkCpuSupport(); cpu[0] != '\0') errors.push_back(cpu);
  const FluidDesc& f = inScene.fluid;
  if (!(f.spacing > 0.0f) || !(f.restDensity > 0.0f) || !(f.supportFactor >= 1.0f)) {
    errors.push_back("scene: fluid spacing and rest_density must be > 0 and support_factor >= 1");
  }
  if (inScene.solver.gamma < 1.0f || inScene.solver.gamma > 7.0f ||
      inScene.solver.gamma != std::floor(inScene.solver.gamma)) {
    errors.push_back("scene: solver gamma must be an integer in 1..7");
  }
  if (!errors.empty()) return errors;

  w->m_h = f.spacing * f.supportFactor;
  w->m_grid.setRadius(w->m_h);
  w->m_grid.setMode(inScene.neighborMode);
  w->m_pOverRho2 = w->m_store.addColumn("p_over_rho2", ColumnKind::Float, Persistence::Scratch);
  w->m_vol = w->m_store.addColumn("volume", ColumnKind::Float, Persistence::Scratch);
  w->m_wgx = w->m_store.addColumn("wall_grad_x", ColumnKind::Float, Persistence::Scratch);
  w->m_wgy = w->m_store.addColumn("wall_grad_y", ColumnKind::Float, Persistence::Scratch);
  w->m_wgz = w->m_store.addColumn("wall_grad_z", ColumnKind::Float, Persistence::Scratch);
  w->m_clearance = w->m_store.addColumn("wall_clearance", ColumnKind::Float, Persistence::Scratch);
  auto prims = buildPrimitives(inScene.colliders, f.spacing, w->m_h);
  if (!prims) return prims.errors();
  w->m_prims = std::move(prims.value());
  if (!w->m_prims.empty()) w->m_wallTable = WallKernelTable(f.kernel, w->m_h, f.spacing);

  for (std::size_t k = 0; k < inScene.effects.size(); ++k) {
    auto effect = createEffect(inScene.effects[k], w->m_store, "scene: /effects/" + std::to_string(k));
    if (!effect) {
      errors.insert(errors.end(), effect.errors().begin(), effect.errors().end());
      continue;
    }
    w->m_effects.push_back(std::move(effect.value()));
  }
  if (!errors.empty()) return errors;

  // Moving bodies at their t = 0 pose, for blocks clear of walls.
  w->poseBodies(0.0);
  // Fill the blocks: particles at min + (i + 1/2) s, so the first layer sits s/2 from a wall at min.
  const float s = f.spacing;
  // The mass that puts the lattice at rest density under the scene's kernel (see latticeSum).
  const float mass = static_cast<float>(f.restDensity * s * s * s / latticeSum(f.kernel, w->m_h, s));
  float topZ = -1e30f, lowZ = 1e30f, maxV = 0.0f;
  for (const BlockDesc& b : inScene.blocks) {
    const auto count = [&](float inLo, float inHi) {
      return static_cast<uint32_t>(std::max(0.0f, std::floor((inHi - inLo) / s + 1e-4f)));
    };
    const uint32_t nx = count(b.min.x, b.max.x), ny = count(b.min.y, b.max.y), nz = count(b.min.z, b.max.z);
    const uint64_t total = uint64_t(nx) * ny * nz;
    if (total > 50'000'000ull) {
      return Errors{"scene: a block holds " + std::to_string(total) +
                    " particles (limit 50 000 000); raise fluid.spacing or shrink the block"};
    }
    // A cylinder keeps the lattice points inside the ellipse inscribed in the box's x-y extent; a block
    // clear of walls drops those closer than s/2 to a collider, as an emitter does (a fill that follows
    // a curved vessel: a cylinder wider than the pot's foot, clipped by the pot's wall).
    const Vec3 centre = (b.min + b.max) * 0.5f, half = (b.max - b.min) * 0.5f;
    const auto keep = [&](const Vec3& inP) {
      if (b.cylinder) {
        const float u = (inP.x - centre.x) / half.x, v = (inP.y - centre.y) / half.y;
        if (u * u + v * v > 1.0f) return false;
      }
      if (b.clearOfWalls)
        for (const Primitive& prim : w->m_prims)
          if (prim.distanceOnly(inP.x, inP.y, inP.z) < 0.5f * s) return false;
      return true;
    };
    std::vector<Vec3> points;
    points.reserve(total);
    for (uint32_t k = 0; k < nz; ++k)
      for (uint32_t j = 0; j < ny; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
          const Vec3 q{b.min.x + (float(i) + 0.5f) * s, b.min.y + (float(j) + 0.5f) * s, b.min.z + (float(k) + 0.5f) * s};
          if (keep(q)) points.push_back(q);
        }
    uint32_t first = w->m_store.append(static_cast<uint32_t>(points.size()));
    ParticleStore& st = w->m_store;
    for (const Vec3& q : points) {
      st.floats(ParticleStore::kPosX)[first] = q.x;
      st.floats(ParticleStore::kPosY)[first] = q.y;
      st.floats(ParticleStore::kPosZ)[first] = q.z;
      st.floats(ParticleStore::kVelX)[first] = b.velocity.x;
      st.floats(ParticleStore::kVelY)[first] = b.velocity.y;
      st.floats(ParticleStore::kVelZ)[first] = b.velocity.z;
      st.floats(ParticleStore::kMass)[first] = mass;
      st.uints(ParticleStore::kId)[first] = first;
      ++first;
    }
    topZ = std::max(topZ, b.max.z);
    lowZ = std::min(lowZ, b.min.z);
    maxV = std::max(maxV, length(b.velocity));
  }
  for (const ColliderDesc& c : inScene.colliders) {
    if (c.type == ColliderType::Plane && std::abs(normalize(c.normal).z) > 0.5f) lowZ = std::min(lowZ, c.point.z);
    if (c.type == ColliderType::OpenBox) lowZ = std::min(lowZ, c.min.z);
    if (c.type == ColliderType::Sphere) lowZ = std::min(lowZ, c.center.z - c.radius);
  }
  // Speed of sound: 10 x the largest expected speed keeps density fluctuations near 1 %
  // (Becker & Teschner 2007, sec. 3: eta ~ v^2 / c^2).
  float cs = inScene.solver.speedOfSound;
  if (cs <= 0.0f) {
    const float g = length(inScene.gravity);
    const float fall = topZ > lowZ ? std::sqrt(2.0f * g * (topZ - lowZ)) : 0.0f;
    cs = std::max(1.0f, 10.0f * (fall + maxV));
  }
  w->m_cs = cs;
  w->m_nextId = w->m_store.size();
  for (std::size_t k = 0; k < inScene.emitters.size(); ++k) {
    const EmitterDesc& e = inScene.emitters[k];
    if (e.collider >= int(inScene.colliders.size()))
      return Errors{"scene: /emitters/" + std::to_string(k) + "/collider: no collider " + std::to_string(e.collider)};
    w->m_emitters.emplace_back(e, f.spacing, mass);
  }
  if (inScene.solver.type == SolverType::Dfsph) {
    // A full neighbourhood: the particles of a cubic lattice within h, (4/3) pi (h / s)^3.
    const float expected = 4.18879f * f.supportFactor * f.supportFactor * f.supportFactor;
    w->m_dfsph = std::make_unique<DfsphSolver>(w->m_store, inScene.solver, expected);
    for (const auto& e : w->m_effects)
      if (e->readsPairList() && e->stage() == EffectStage::Forces) w->m_dfsph->listDistances(true);
  }
  w->m_tait = f.restDensity * cs * cs / inScene.solver.gamma;
  return w;
}

FrameStats World::stats() const {
  FrameStats st;
  st.time = m_time;
  st.steps = m_steps;
  st.dt = m_lastDt;
  st.densityIterations = m_densityIterations;
  for (const Emitter& e : m_emitters) st.emitted += e.emittedParticles();
  st.divergenceIterations = m_divergenceIterations;
  const uint32_t n = m_store.size();
  st.particles = n;
  if (n == 0) return st;
  const float rho0 = m_scene.fluid.restDensity;
  const float* x = m_store.floats(ParticleStore::kPosX);
  const float* z = m_store.floats(ParticleStore::kPosZ);
  const float* vx = m_store.floats(ParticleStore::kVelX);
  const float* vy = m_store.floats(ParticleStore::kVelY);
  const float* vz = m_store.floats(ParticleStore::kVelZ);
  const float* m = m_store.floats(ParticleStore::kMass);
  const float* rho = m_store.floats(ParticleStore::kDensity);
  double ke = 0, errSum = 0;
  float errMax = 0, vMax2 = 0, front = -1e30f, column = -1e30f;
  const BlockDesc* first = m_scene.blocks.empty() ? nullptr : &m_scene.blocks[0];
  for (uint32_t i = 0; i < n; ++i) {
    const float v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    ke += 0.5 * m[i] * v2;
    vMax2 = std::max(vMax2, v2);
    const float err = (rho[i] - rho0) / rho0;
    errMax = std::max(errMax, err);
    errSum += std::max(err, 0.0f);
    front = std::max(front, x[i]);
    if (first != nullptr && x[i] < first->min.x + 2.0f * m_scene.fluid.spacing) column = std::max(column, z[i]);
  }
  st.kineticEnergy = ke;
  st.maxDensityError = errMax;
  st.meanDensityError = static_cast<float>(errSum / n);
  st.maxSpeed = std::sqrt(vMax2);
  if (first != nullptr) {
    st.surgeFront = front - first->min.x;
    st.columnHeight = column > -1e29f ? column - first->min.z : 0.0f;
  }
  return st;
}

uint64_t World::stateHash() const {
  // FNV-1a over (id, x, y, z, vx, vy, vz) in id order, so the sort order does not matter.
  const uint32_t n = m_store.size();
  std::vector<uint32_t> byId(n);
  const uint32_t* id = m_store.uints(ParticleStore::kId);
  for (uint32_t i = 0; i < n; ++i) byId[i] = i;
  std::sort(byId.begin(), byId.end(), [&](uint32_t a, uint32_t b) { return id[a] < id[b]; });
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint32_t inWord) {
    for (int b = 0; b < 4; ++b) {
      h ^= (inWord >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  const ColumnId cols[] = {ParticleStore::kPosX, ParticleStore::kPosY, ParticleStore::kPosZ,
                           ParticleStore::kVelX, ParticleStore::kVelY, ParticleStore::kVelZ};
  for (uint32_t i : byId) {
    mix(id[i]);
    for (ColumnId c : cols) mix(m_store.uints(c)[i]);
  }
  return h;
}

}  // namespace sph
