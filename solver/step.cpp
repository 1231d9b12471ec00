// The two step sequences, each one readable list of stages, timed into StageTimes under the same names.
//
// WCSPH (Becker & Teschner 2007; Koschier et al. 2019, Algorithm 1 with a state equation):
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
//
// DFSPH (Bender & Koschier 2017, Algorithm 2, with the divergence solve moved to the top of the next
// step, which is the same sequence):
//   1. sort by cell
//   2. density           rho_i and the DFSPH factor alpha_i                        (pressure/dfsph_solver.h)
//   3. divergence solve  D rho / Dt -> 0 for the velocities the last step left
//   4. forces            a = g + every force effect (viscosity as its own pass)
//   5. time step         CFL on v_max (no sound speed), force and effect limits
//   6. integrate v       v* = v + dt a, then velocity effects
//   7. density solve     rho* -> rho0 for the step about to be taken
//   8. integrate x       x += dt v*
//   9. collide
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
  const WallSet walls{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h, m_store.floats(m_clearance)};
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

void World::applyNonPressureForces() {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  setAcceleration(m_pool, v, m_scene.gravity);
  // Right after the divergence solve its pair list and velocity records are current: effects that can
  // read them skip the cell walk.
  const ListedPairs listed = m_dfsph ? m_dfsph->listedAfterSolve() : ListedPairs{};
  const EffectContext ctx{m_pool, m_grid, v, m_scene.fluid.kernel, m_h, 0.0f, listed};
  for (const auto& e : m_effects)
    if (e->stage() == EffectStage::Forces) e->apply(ctx);
}

void World::collidePass(float inDt, StepStatus& ioStatus) {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  // The density pass of this step wrote every particle's wall clearance (no particle was added since).
  const CollideResult c = collide(m_pool, m_prims, 0.5f * m_scene.fluid.spacing, inDt, v, m_store.floats(m_clearance));
  ioStatus.projected = c.projected;
  ioStatus.nonFinite = c.nonFinite;
  if (c.projected > 0) ioStatus.flags |= kPenetration;
  if (c.nonFinite > 0) ioStatus.flags |= kNonFinite;
}

float World::chooseTimeStep(float inMaxDt, StepStatus& ioStatus) {
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  const Motion motion = measureMotion(m_pool, v);
  const SolverDesc& s = m_scene.solver;
  if (s.type == SolverType::Dfsph) {
    // Incompressible: no sound speed, only the particle's own motion over the step (B&K 2015 sec. 5:
    // CFL on the velocity after the step's acceleration). With |v + a dt| <= v + a dt, the largest dt with
    // dt (v + a dt) <= cfl h is the positive root 2 cfl h / (v + sqrt(v^2 + 4 a cfl h)); any shorter step
    // keeps the bound. (Before the thirteenth session: v + a dt_max, a longer step than the one taken.)
    const float v0 = std::sqrt(motion.maxV2), a0 = std::sqrt(motion.maxA2), reach = s.cfl * m_h;
    const float root = v0 + std::sqrt(v0 * v0 + 4.0f * a0 * reach);
    float stable = root > 0.0f ? 2.0f * reach / root : 1e30f;
    if (motion.maxA2 > 0.0f) stable = std::min(stable, 0.25f * std::sqrt(m_h / std::sqrt(motion.maxA2)));
    for (const auto& e : m_effects) stable = std::min(stable, e->maxTimeStep(m_h));
    ioStatus.stableDt = stable;
    if (s.maxTimeStep > stable) ioStatus.flags |= kDtCapped;
    float dt = std::max(std::min({stable, s.maxTimeStep, inMaxDt}), std::min(s.minTimeStep, inMaxDt));
    // No sliver before a frame time: when the step would leave less than half of itself to go, take half
    // of what remains now instead (both halves are shorter than dt, so still stable). The density solve
    // removes the whole remaining compression within its step, so a sliver turns a 1 % compression into
    // metres per second: a 10 us step left by a stable step 10 us short of the frame flung a particle
    // out of the cup at 10 m/s, and it then held every step at 0.2 ms for 2 s of the pour (measured).
    if (inMaxDt > dt && inMaxDt - dt < 0.5f * dt) dt = 0.5f * inMaxDt;
    return dt;
  }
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
  // Moving bodies take their pose for the start of the step; after it, emitters add the fluid that
  // left them during it (the new particles join the next step's sort).
  poseBodies(m_time);
  const Clock::time_point start = Clock::now();
  StepStatus s;
  {
    // Small steps: the workers wait for the step's loops instead of sleeping between them.
    const TaskPool::Hold team(m_pool, m_store.size() < TaskPool::kHoldBelow);
    s = m_dfsph ? stepDfsph(inMaxDt) : stepWcsph(inMaxDt);
  }
  // The bookkeeping both sequences share.
  m_time += s.dt;
  m_lastDt = s.dt;
  ++m_steps;
  ++m_times.steps;
  m_times.total += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!m_emitters.empty()) {
    poseBodies(m_time);
    emitPass(s.dt);
  }
  return s;
}

void World::poseBodies(double inT) {
  for (std::size_t k = 0; k < m_prims.size() && k < m_scene.colliders.size(); ++k)
    movePrimitive(m_prims[k], m_scene.colliders[k], inT);
}

void World::emitPass(float inDt) {
  for (std::size_t k = 0; k < m_emitters.size(); ++k) {
    const int body = m_scene.emitters[k].collider;
    m_emitters[k].emit(m_time, inDt, body >= 0 ? &m_prims[body] : nullptr, body >= 0 ? &m_scene.colliders[body] : nullptr,
                       m_prims, 0.5f * m_scene.fluid.spacing, m_store, m_nextId);
  }
}

StepStatus World::stepWcsph(float inMaxDt) {
  StepStatus status;
  StageTimer timer;
  StageTimes& t = m_times;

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
  collidePass(dt, status);
  timer.lap(t.collide);

  return status;
}

StepStatus World::stepDfsph(float inMaxDt) {
  StepStatus status;
  StageTimer timer;
  StageTimes& t = m_times;
  const SolverDesc& s = m_scene.solver;

  // 1. Sort by cell.
  sortByCell();
  timer.lap(t.sort);
  // 2. Density and the DFSPH factor of the positions the last step reached.
  const FluidView v = makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz);
  const WallSet walls{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h, m_store.floats(m_clearance)};
  const DfsphContext ctx{m_pool, m_grid, walls, v, m_scene.fluid.kernel};
  m_dfsph->computeDensityAndFactor(ctx, m_store);
  timer.lap(t.density);
  // 3. Divergence-free velocities (B&K 2017 sec. 4.2), over the step the positions last moved by.
  if (s.divergenceSolve && m_lastDt > 0.0f) {
    const SolveReport r = m_dfsph->solveDivergence(ctx, m_store, m_lastDt);
    status.divergenceIterations = static_cast<uint32_t>(r.iterations);
    m_divergenceIterations += status.divergenceIterations;
    status.divergenceError = r.error;
    if (r.measured && r.error > s.divergenceTolerance) status.flags |= kSolverNotConverged;
  }
  timer.lap(t.divergence);
  // 4. Non-pressure forces: gravity and every force effect.
  applyNonPressureForces();
  timer.lap(t.forces);
  // 5. Time step.
  const float dt = chooseTimeStep(inMaxDt, status);
  status.dt = dt;
  // 6. Predicted velocities v* = v + dt a, then velocity filters.
  integrateVelocity(m_pool, v, dt);
  timer.lap(t.integrate);
  const EffectContext ectx{m_pool, m_grid, v, m_scene.fluid.kernel, m_h, dt};
  for (const auto& e : m_effects)
    if (e->stage() == EffectStage::Velocity) e->apply(ectx);
  timer.lap(t.effects);
  // 7. Constant density (B&K 2017 sec. 4.1): correct v* so that the step ends at rho0.
  const SolveReport r = m_dfsph->solveDensity(ctx, m_store, dt);
  status.densityIterations = static_cast<uint32_t>(r.iterations);
  m_densityIterations += status.densityIterations;
  status.densityError = r.error;
  if (r.measured && r.error > s.densityTolerance) status.flags |= kSolverNotConverged;
  timer.lap(t.pressure);
  // 8-9. Move and collide.
  integratePosition(m_pool, v, dt);
  timer.lap(t.integrate);
  collidePass(dt, status);
  timer.lap(t.collide);

  return status;
}

StepStatus World::advanceTo(double inTime) {
  StepStatus all;
  while (m_time < inTime - 1e-9) {
    // Land on inTime without a sliver of a last step: when what remains is between one and two of the
    // last steps, take half of it now. A sliver would make DFSPH correct the whole remaining density
    // error in microseconds, with pressures that the warm start would then carry into the next step.
    // "More than one step" has a margin: after a halving, what remains equals the step just taken up to
    // the rounding of a float step against double time, and without the margin rounding upwards halved
    // it again, and again (0.7, 0.35, 0.18, 0.09 ms to end a frame, measured in the pour).
    constexpr double kLandingSlack = 1e-3;
    double request = inTime - m_time;
    if (m_lastDt > 0.0f && request > m_lastDt * (1.0 + kLandingSlack) && request < 2.0 * m_lastDt) request *= 0.5;
    const StepStatus s = step(static_cast<float>(request));
    all.flags |= s.flags;
    all.projected += s.projected;
    all.nonFinite += s.nonFinite;
    all.densityIterations += s.densityIterations;
    all.divergenceIterations += s.divergenceIterations;
    all.densityError = s.densityError;
    all.divergenceError = s.divergenceError;
    all.dt = s.dt;
    all.stableDt = s.stableDt;
    if (s.dt <= 0.0f) break;  // cannot progress (zero minimum step): report rather than spin
  }
  if (m_time > inTime - 1e-9) m_time = std::max(m_time, inTime);
  return all;
}

}  // namespace sph
