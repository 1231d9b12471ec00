// collide (see collide.h): per particle, a skip test against the step's wall clearance, the path sampled
// for a solid it crossed whole, the path back out of walls it ends inside, then a few projection sweeps
// over every solid.
#include "colliders/collide.h"

#include <algorithm>
#include <cmath>

namespace sph {
namespace {

/// The first loop's mesh distances are kept for the first sweep while the particle has not moved (the
/// same samples; a mesh distance costs a trilinear sample and collide takes one per mesh and particle).
constexpr std::size_t kCachedMeshes = 8;

/// The most points a step's path is sampled at for a solid it crossed whole: paths up to this many
/// particle radii (32 spacings; a stable step moves less than one) are followed exactly.
constexpr int kMaxPathSamples = 64;

/// Whether a particle can pass through the solid: a mesh's shell, a box's walls and a ball have a far
/// side that projecting along the normal can push a deep particle out of. A plane's half-space has none.
bool hasFarSide(const Primitive& inP) { return inP.kind != Primitive::Kind::HalfSpace; }

/// A margin for the rounding of x + dt v and of the fields' own sampling (a few float ulps of x).
float roundingMargin(Vec3 inX, float inRadius) {
  return 1e-6f * (std::abs(inX.x) + std::abs(inX.y) + std::abs(inX.z)) + 1e-4f * inRadius;
}

Vec3 positionOf(const FluidView& inV, uint32_t inI) { return {inV.x[inI], inV.y[inI], inV.z[inI]}; }
Vec3 velocityOf(const FluidView& inV, uint32_t inI) { return {inV.vx[inI], inV.vy[inI], inV.vz[inI]}; }

void setPosition(const FluidView& ioV, uint32_t inI, Vec3 inX) {
  ioV.x[inI] = inX.x;
  ioV.y[inI] = inX.y;
  ioV.z[inI] = inX.z;
}

bool isFinite(const FluidView& inV, uint32_t inI) {
  return std::isfinite(inV.x[inI]) && std::isfinite(inV.y[inI]) && std::isfinite(inV.z[inI]) &&
         std::isfinite(inV.vx[inI]) && std::isfinite(inV.vy[inI]) && std::isfinite(inV.vz[inI]);
}

/// The velocity response at a contact with normal n: keep restitution * |vn| outwards; tangentially a
/// Coulomb-like loss proportional to the normal impulse, never reversing the sliding direction.
/// Velocities relative to the solid's own (a moving mesh's wall velocity).
void respond(const FluidView& ioV, uint32_t inI, const Primitive& inP, Vec3 inN) {
  const Vec3 w = inP.velocityAt(positionOf(ioV, inI));
  const float rx = ioV.vx[inI] - w.x, ry = ioV.vy[inI] - w.y, rz = ioV.vz[inI] - w.z;
  const float vn = rx * inN.x + ry * inN.y + rz * inN.z;
  if (vn >= 0.0f) return;
  const float tx = rx - vn * inN.x, ty = ry - vn * inN.y, tz = rz - vn * inN.z;
  const float vt = std::sqrt(tx * tx + ty * ty + tz * tz);
  const float impulse = (1.0f + inP.restitution) * -vn;
  const float keep = vt > 0.0f ? std::max(0.0f, 1.0f - inP.friction * impulse / vt) : 0.0f;
  const float vnNew = -inP.restitution * vn;
  ioV.vx[inI] = w.x + tx * keep + vnNew * inN.x;
  ioV.vy[inI] = w.y + ty * keep + vnNew * inN.y;
  ioV.vz[inI] = w.z + tz * keep + vnNew * inN.z;
}

/// Puts particle i back where the segment inStart -> inNow (of the step's path) first met inP's contact
/// distance, found by bisection to 1e-3 of the contact distance along it (at most 12 halvings; inStart is
/// outside), and lets the rest of its step's motion, from there to inEnd, continue along the wall with its
/// normal part removed: stopping at the contact point instead froze sliding particles while they kept
/// their velocity, and the pressure that built up behind them flung fluid out of the cup (measured).
void placeAtContact(const FluidView& ioV, uint32_t inI, const Primitive& inP, Vec3 inStart, Vec3 inNow, Vec3 inEnd,
                    float inRadius) {
  const float path = length(inNow - inStart);
  const int halvings = std::clamp(static_cast<int>(std::ceil(std::log2(path / (1e-3f * inRadius) + 1.0f))), 1, 12);
  float lo = 0.0f, hi = 1.0f;
  for (int k = 0; k < halvings; ++k) {
    const float mid = 0.5f * (lo + hi);
    const Vec3 q = inStart + (inNow - inStart) * mid;
    (inP.distanceOnly(q.x, q.y, q.z) - inRadius >= 0.0f ? lo : hi) = mid;
  }
  const Vec3 q = inStart + (inNow - inStart) * lo;
  Vec3 n;
  inP.distance(q.x, q.y, q.z, n);
  const Vec3 rest = inEnd - q;
  setPosition(ioV, inI, q + (rest - n * dot(rest, n)));
  respond(ioV, inI, inP, n);
}

/// A particle that crossed into the solid inP this step (a mesh's thin shell, a box's wall, a ball) is put
/// back where its path met the contact distance, and slides on along the wall. Projecting along the
/// normal instead would push a particle that passed the middle of a wall out of its far side: through
/// the wall. inD0 is its distance now. Returns whether it moved.
bool returnAlongPath(const FluidView& ioV, uint32_t inI, const Primitive& inP, float inD0, float inRadius,
                     float inDt) {
  const Vec3 now = positionOf(ioV, inI);
  const Vec3 start = now - velocityOf(ioV, inI) * inDt;
  const float dStart = inP.distanceOnly(start.x, start.y, start.z);
  if (dStart - inRadius < 0.0f) return false;  // was inside already
  // Still outside the solid, after a path too short to have been inside it on the way: entering and
  // leaving again takes at least (d_start + d_end - 2 jump) / L of path. The sweeps' projection along the
  // normal is then exact, and no bisection is needed. This is most contacts: the wall layer, pressed a
  // few micrometres in by the solve.
  const float path = length(now - start);
  if (inD0 > 0.0f && dStart + inD0 > inP.lipschitz() * path * 1.001f + 2.0f * (inP.jump() + roundingMargin(now, inRadius)))
    return false;
  placeAtContact(ioV, inI, inP, start, now, now, inRadius);
  return true;
}

/// What crossThrough() found.
enum class Crossing { None, Returned, TooLong };

/// A particle whose step took it through a whole solid, in on one side and out of the other so that its
/// end lies outside, is put back where its path first met the contact distance. The path is sampled at
/// most one particle radius r apart: a solid grown by r is at least 2r thick, so a path through it has a
/// sample within r/2 of the wall's middle, at least r/2 deep in the grown solid. A sample counts as
/// inside only beyond r/4: a particle sliding along a curved wall at the contact distance dips a few
/// micrometres into it between its ends, which is the sweeps' to correct, not a crossing. A path longer than kMaxPathSamples radii is sampled at kMaxPathSamples
/// points only and reported as TooLong: a wall between two samples may have been crossed.
Crossing crossThrough(const FluidView& ioV, uint32_t inI, const std::vector<Primitive>& inPrims, float inRadius,
                      float inDt) {
  const Vec3 now = positionOf(ioV, inI);
  const Vec3 start = now - velocityOf(ioV, inI) * inDt;
  const float path = length(now - start);
  if (!(path > inRadius)) return Crossing::None;
  const int wanted = static_cast<int>(std::ceil(std::min(path / inRadius, 1e9f)));
  const int intervals = std::min(wanted, kMaxPathSamples);
  Vec3 before = start;
  for (int k = 1; k < intervals; ++k) {
    const Vec3 q = start + (now - start) * (float(k) / float(intervals));
    for (const Primitive& p : inPrims) {
      if (!hasFarSide(p) || p.distanceOnly(q.x, q.y, q.z) >= 0.75f * inRadius) continue;
      // Inside at q. A particle that ends inside too is returnAlongPath's; one that began inside is the
      // sweeps'.
      if (p.distanceOnly(now.x, now.y, now.z) - inRadius < 0.0f) continue;
      if (p.distanceOnly(before.x, before.y, before.z) - inRadius < 0.0f) continue;
      placeAtContact(ioV, inI, p, before, q, now, inRadius);
      return Crossing::Returned;
    }
    before = q;
  }
  return wanted > kMaxPathSamples ? Crossing::TooLong : Crossing::None;
}

/// Projects particle i out of every solid it is inside, in a few sweeps: leaving one solid (or one face of
/// a concave mesh corner) may enter the next; the alternating projections converge geometrically in a
/// corner (4 sweeps left a particle 0.4 um inside the cup's floor-wall corner, measured). With inCached,
/// inMeshDistance holds the first meshes' distances at the current position until it moves. Returns
/// whether it moved.
bool projectOut(const FluidView& ioV, uint32_t inI, const std::vector<Primitive>& inPrims, float inRadius,
                const float* inMeshDistance, bool inCached) {
  bool moved = false;
  for (int sweep = 0; sweep < 8; ++sweep) {
    bool inside = false;
    for (std::size_t pi = 0; pi < inPrims.size(); ++pi) {
      const Primitive& p = inPrims[pi];
      const bool cached = inCached && !moved && sweep == 0 && pi < kCachedMeshes && p.kind == Primitive::Kind::Mesh;
      if ((cached ? inMeshDistance[pi] : p.distanceOnly(ioV.x[inI], ioV.y[inI], ioV.z[inI])) - inRadius >= 0.0f) continue;
      Vec3 n;
      const float d = p.distance(ioV.x[inI], ioV.y[inI], ioV.z[inI], n) - inRadius;
      if (d >= 0.0f) continue;
      inside = moved = true;
      // Project to the contact distance, a hair beyond it so that rounding (and, for a mesh, the
      // trilinear field's curvature) cannot leave it inside.
      const float push = -d + (p.kind == Primitive::Kind::Mesh ? 2e-3f : 1e-6f) * inRadius;
      ioV.x[inI] += n.x * push;
      ioV.y[inI] += n.y * push;
      ioV.z[inI] += n.z * push;
      respond(ioV, inI, p, n);
    }
    if (!inside) break;
  }
  return moved;
}

}  // namespace

CollideResult collide(const TaskPool& inPool, const std::vector<Primitive>& inPrims, float inRadius, float inDt,
                      const FluidView& ioV, const float* inClearance, float inSolidMove) {
  constexpr uint32_t kBlock = 512;
  // A particle's distance to any solid falls by at most lipschitz * |move| + jump over the step's move
  // |x_end - x_start| = dt |v| (the positions moved only by integratePosition since the density pass).
  float lipschitz = 0.0f, jump = 0.0f;
  for (const Primitive& p : inPrims) lipschitz = std::max(lipschitz, p.lipschitz()), jump = std::max(jump, p.jump());
  std::vector<CollideResult> blocks(TaskPool::blockCount(ioV.n, kBlock));
  inPool.parallelFor(ioV.n, kBlock, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CollideResult r;
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      if (!isFinite(ioV, i)) {
        ++r.nonFinite;
        continue;
      }
      if (inClearance) {
        // Clear of every wall after the whole move, its own and the solids'.
        const float move = inDt * length(velocityOf(ioV, i)) + inSolidMove;
        if (inClearance[i] - lipschitz * move * 1.001f - jump - roundingMargin(positionOf(ioV, i), inRadius) > inRadius)
          continue;
      }
      // A solid crossed whole during the step, then walls it ends inside, along the path; the inside
      // tests use the distance alone.
      const Crossing crossing = crossThrough(ioV, i, inPrims, inRadius, inDt);
      r.crossed += crossing == Crossing::Returned ? 1u : 0u;
      r.untracked += crossing == Crossing::TooLong ? 1u : 0u;
      bool moved = crossing == Crossing::Returned;
      float meshDistance[kCachedMeshes];
      for (std::size_t pi = 0; pi < inPrims.size(); ++pi) {
        const Primitive& p = inPrims[pi];
        if (!hasFarSide(p)) continue;
        const float d0 = p.distanceOnly(ioV.x[i], ioV.y[i], ioV.z[i]);
        if (pi < kCachedMeshes) meshDistance[pi] = d0;
        if (d0 - inRadius >= 0.0f) continue;
        moved = returnAlongPath(ioV, i, p, d0, inRadius, inDt) || moved;
      }
      moved = projectOut(ioV, i, inPrims, inRadius, meshDistance, !moved) || moved;
      r.projected += moved ? 1u : 0u;
    }
    blocks[inBlock] = r;
  });
  CollideResult out;
  for (const CollideResult& b : blocks) {
    out.projected += b.projected;
    out.nonFinite += b.nonFinite;
    out.crossed += b.crossed;
    out.untracked += b.untracked;
  }
  return out;
}

}  // namespace sph
