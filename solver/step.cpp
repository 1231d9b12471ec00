// The WCSPH step as one readable sequence of stages (Becker & Teschner 2007; Koschier et al. 2019,
// Algorithm 1 with a state equation). Each stage is timed into StageTimes under the same name.
//
//   1. sort by cell      keys, counting sort, permute every persistent column     (grid/cell_grid.h)
//   2. density           rho_i = sum_j m_j W_ij + walls                            (passes/sph_passes.h)
//   3. pressure          Tait equation of state, clamped at 0
//   4. forces            gravity + symmetric pressure force + wall pressure (+ fused viscosity)
//   5. force effects     other force effects, in the scene's order                 (effects/)
//   6. time step         CFL on c_s + v_max, force and effect limits, capped to the request
//   7. integrate v       v += dt a
//   8. velocity effects  e.g. XSPH
//   9. integrate x       x += dt v
//  10. collide           project out of solids, restitution and friction
#include <algorithm>
#include <chrono>
#include <cmath>

#include "passes/sph_passes.h"
#include "sph/world.h"

namespace sph {
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the time since the last call to one StageTimes field (compiled to nothing without SPH_PROFILE).
class StageTimer {
 public:
  StageTimer() : m_last(now()) {}
  void lap(double& ioField) {
#if defined(SPH_PROFILE)
    const Clock::time_point t = now();
    ioField += std::chrono::duration<double, std::milli>(t - m_last).count();
    m_last = t;
#else
    (void)ioField;
#endif
  }

 private:
  static Clock::time_point now() {
#if defined(SPH_PROFILE)
    return Clock::now();
#else
    return {};
#endif
  }
  Clock::time_point m_last;
};

}  // namespace

void World::sortByCell() {
  m_grid.rebuild(m_pool, m_store.floats(ParticleStore::kPosX), m_store.floats(ParticleStore::kPosY),
                 m_store.floats(ParticleStore::kPosZ), m_store.size());
  m_store.permute(m_pool, m_grid.permutation());
}

void World::computeDensityPass() {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  const WallSet walls{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h};
  if (m_scene.fluid.kernel == KernelType::CubicSpline) {
    computeDensity<simd::FloatW>(m_pool, m_grid, CubicSpline(m_h), walls, v);
  } else {
    computeDensity<simd::FloatW>(m_pool, m_grid, WendlandC2(m_h), walls, v);
  }
}

void World::computeForcesPass() {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  const WallSet walls{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h};
  // Viscosity effects join the pressure force's neighbour walk (Effect::fusedViscosity).
  float nu = 0.0f;
  for (const auto& e : m_effects) nu += e->fusedViscosity();
  if (m_scene.fluid.kernel == KernelType::CubicSpline) {
    computePressureAcc<simd::FloatW>(m_pool, m_grid, CubicSpline(m_h), walls, m_scene.gravity, nu, v);
  } else {
    computePressureAcc<simd::FloatW>(m_pool, m_grid, WendlandC2(m_h), walls, m_scene.gravity, nu, v);
  }
}

float World::chooseTimeStep(float inMaxDt, StepStatus& ioStatus) {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  const Motion motion = measureMotion(m_pool, v);
  const SolverDesc& s = m_scene.solver;
  // Monaghan 1992 / Becker & Teschner 2007 eq. (9): acoustic CFL and the force criterion. The sound speed
  // is the Tait EOS's local one at the most compressed particle, c = c0 (rho / rho0)^((gamma - 1) / 2):
  // with c0 alone, an impact that compresses fluid against a wall resolves its pressure wave too coarsely
  // and the stiff EOS flings particles off with more energy than they came with.
  const float compression = std::max(1.0f, motion.maxRho / m_scene.fluid.restDensity);
  const float cLocal = m_cs * std::pow(compression, 0.5f * (s.gamma - 1.0f));
  float stable = s.cfl * m_h / (cLocal + std::sqrt(motion.maxV2));
  if (motion.maxA2 > 0.0f) stable = std::min(stable, 0.25f * std::sqrt(m_h / std::sqrt(motion.maxA2)));
  for (const auto& e : m_effects) stable = std::min(stable, e->maxTimeStep(m_h));
  if (!std::isfinite(stable)) stable = s.minTimeStep;
  ioStatus.stableDt = stable;
  if (s.maxTimeStep > stable) ioStatus.flags |= kDtCapped;
  float dt = std::min({stable, s.maxTimeStep, inMaxDt});
  if (stable < s.minTimeStep) {
    ioStatus.flags |= kDtBelowMinimum;
    dt = std::min(s.minTimeStep, inMaxDt);
  }
  return dt;
}

StepStatus World::step(float inMaxDt) {
  StepStatus status;
  StageTimer timer;
  StageTimes& t = m_times;
  const Clock::time_point start = Clock::now();

  // 1. Sort by cell: afterwards every column is in cell order and the grid's runs index it.
  sortByCell();
  timer.lap(t.sort);
  // 2. Density by summation, plus the walls' share.
  computeDensityPass();
  timer.lap(t.density);
  // 3. Pressure from the Tait equation of state.
  FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  computePressureTait(m_pool, v, m_scene.fluid.restDensity, m_tait, static_cast<int>(m_scene.solver.gamma));
  timer.lap(t.pressure);
  // 4. Gravity and the symmetric pressure force (writes the acceleration columns), plus any viscosity
  //    effect, fused into the same neighbour walk.
  computeForcesPass();
  timer.lap(t.forces);
  // 5. Other force effects add to the acceleration.
  const EffectContext ctxNoDt{m_pool, m_grid, v, m_scene.fluid.kernel, m_h, 0.0f};
  for (const auto& e : m_effects)
    if (e->stage() == EffectStage::Forces && e->fusedViscosity() == 0.0f) e->apply(ctxNoDt);
  timer.lap(t.effects);
  // 6. Time step from the state just computed.
  const float dt = chooseTimeStep(inMaxDt, status);
  status.dt = dt;
  // 7-9. Symplectic Euler, with velocity filters between the two halves.
  integrateVelocity(m_pool, v, dt);
  timer.lap(t.integrate);
  const EffectContext ctx{m_pool, m_grid, v, m_scene.fluid.kernel, m_h, dt};
  for (const auto& e : m_effects)
    if (e->stage() == EffectStage::Velocity) e->apply(ctx);
  timer.lap(t.effects);
  integratePosition(m_pool, v, dt);
  timer.lap(t.integrate);
  // 10. Collide: nothing ends the step inside a solid.
  const CollideResult c = collide(m_pool, m_prims, 0.5f * m_scene.fluid.spacing, v);
  timer.lap(t.collide);
  status.projected = c.projected;
  status.nonFinite = c.nonFinite;
  if (c.projected > 0) status.flags |= kPenetration;
  if (c.nonFinite > 0) status.flags |= kNonFinite;

  m_time += dt;
  m_lastDt = dt;
  ++m_steps;
  ++t.steps;
  t.total += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return status;
}

StepStatus World::advanceTo(double inTime) {
  StepStatus all;
  while (m_time < inTime - 1e-9) {
    const double remaining = inTime - m_time;
    const StepStatus s = step(static_cast<float>(remaining));
    all.flags |= s.flags;
    all.projected += s.projected;
    all.nonFinite += s.nonFinite;
    all.dt = s.dt;
    all.stableDt = s.stableDt;
    if (s.dt <= 0.0f) break;  // cannot progress (zero minimum step): report rather than spin
  }
  if (m_time > inTime - 1e-9) m_time = std::max(m_time, inTime);
  return all;
}

}  // namespace sph
