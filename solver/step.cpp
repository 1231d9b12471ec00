// The two step sequences, each one readable list of stages, timed into StageTimes fields of the same
// names (sph/status.h, StageTimes::kStages), which `teapour run` prints in this order.
//
// WCSPH (Becker & Teschner 2007; Koschier et al. 2019, Algorithm 1 with a state equation):
//   1. pose bodies       moving colliders take their pose for the start of the step
//   2. sort              keys, counting sort, permute every persistent column      (grid/cell_grid.h)
//   3. density           rho_i = sum_j m_j W_ij + walls                             (passes/sph_passes.h)
//   4. pressure          Tait equation of state, clamped at 0
//   5. forces            gravity + symmetric pressure force + wall pressure, with a viscosity effect's
//                        term in the same neighbour walk, then the other force effects   (effects/)
//   6. time step         CFL on c_s + v_max, force and effect limits, capped to the request
//   7. integrate         v += dt a
//   8. velocity effects  e.g. XSPH
//   9. integrate         x += dt v
//  10. collide           project out of solids (moving ones posed for the step's end), restitution and
//                        friction                                                 (colliders/collide.h)
//  11. emit              emitters add the fluid that left them during the step
//
// DFSPH (Bender & Koschier 2017, Algorithm 2, with the divergence solve moved to the top of the next
// step, which is the same sequence):
//   1. pose bodies
//   2. sort
//   3. density           rho_i, the DFSPH factor alpha_i and the pair list      (pressure/dfsph_solver.h)
//   4. divergence solve  D rho / Dt -> 0 for the velocities the last step left. Capped at one iteration
//                        with a warm-started density solve, its velocity correction is deferred to 8
//   5. forces            a = g + every force effect (over the solve's pair list where they can)
//   6. time step         CFL on v_max (no sound speed), force and effect limits
//   7. integrate         v* = v + dt a
//   8. velocity effects
//   9. density solve     rho* -> rho0 for the step about to be taken; its warm-start pass also applies
//                        the divergence correction deferred at 4. A step that lands on the time asked for
//                        leaves the pressure column as its average over the steps since the last such
//                        step and over the neighbours (DfsphSolver::averagePressure)
//  10. integrate         x += dt v*
//  11. collide
//  12. emit
//
// The deferral in DFSPH: the divergence solve's velocity pass and the density solve's warm-start pass
// are both linear in their pressures and read no velocity, so one pass applies both. The forces and the
// CFL step of 5-6 then see the velocities without the divergence correction, which a one-iteration
// solve keeps small; the pour's divergence solve takes 0.11 instead of 0.18 ms per step for it.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "colliders/collide.h"
#include "passes/sph_passes.h"
#include "world_impl.h"

namespace sph {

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

void World::Impl::sortByCell() {
  m_grid.rebuild(m_pool, m_store.floats(ParticleStore::kPosX), m_store.floats(ParticleStore::kPosY),
                 m_store.floats(ParticleStore::kPosZ), m_store.size());
  m_store.permute(m_pool, m_grid.permutation());
}

WallSet World::Impl::wallSet() {
  WallSet w{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h, m_store.floats(m_clearance)};
  if (m_wantNearWalls) {
    m_nearWalls.resize(m_store.size());
    w.nearWalls = m_nearWalls.data();
  }
  return w;
}

void World::Impl::computeDensityPass() {
  const FluidView v = view();
  const WallSet walls = wallSet();
  withKernel(m_scene.fluid.kernel, m_h,
             [&](const auto& inK) { computeDensity<simd::FloatW>(m_pool, m_grid, inK, walls, v); });
}

float World::Impl::fusedViscosity() const {
  float nu = 0.0f;
  for (std::size_t k = 0; k < m_effects.size(); ++k)
    if (m_effectOn[k]) nu += m_effects[k]->needs().viscosityNu;
  return nu;
}

void World::Impl::computeForcesPass() {
  const FluidView v = view();
  const WallSet walls{&m_prims, &m_wallTable, m_scene.fluid.restDensity, m_h};
  // Viscosity effects join the pressure force's neighbour walk: one walk instead of two.
  const float nu = fusedViscosity();
  withKernel(m_scene.fluid.kernel, m_h, [&](const auto& inK) {
    computePressureAcc<simd::FloatW>(m_pool, m_grid, inK, walls, m_scene.gravity, nu, v);
  });
}

void World::Impl::applyForceEffects(const NeighbourSource& inNeighbours, bool inSkipFused) {
  const FluidView v = view();
  const EffectContext ctx{m_pool,  v,       m_scene.fluid.kernel, m_h, 0.0f, inNeighbours, m_time, m_prims, m_wallTable,
                          m_wantNearWalls ? m_nearWalls.data() : nullptr};
  for (std::size_t k = 0; k < m_effects.size(); ++k) {
    const Effect& e = *m_effects[k];
    if (!m_effectOn[k] || e.stage() != EffectStage::Forces) continue;
    if (inSkipFused && e.needs().viscosityNu > 0.0f) {
      m_effects[k]->applyBeyondFused(ctx);
    } else {
      m_effects[k]->apply(ctx);
    }
  }
}

void World::Impl::applyVelocityEffects(float inDt) {
  const FluidView v = view();
  const EffectContext ctx{m_pool, v, m_scene.fluid.kernel, m_h, inDt, NeighbourSource{m_grid}, m_time, m_prims, m_wallTable};
  for (std::size_t k = 0; k < m_effects.size(); ++k)
    if (m_effectOn[k] && m_effects[k]->stage() == EffectStage::Velocity) m_effects[k]->apply(ctx);
}

void World::Impl::collidePass(float inDt, StepStatus& ioStatus) {
  const FluidView v = view();
  // Contacts meet the moving bodies where the step leaves them, which is where the next step's density
  // and contacts find them: a particle cleared against the pose the step began with starts the next one
  // nearer than s / 2 by the body's move (1.0 mm in the pour's tilt, where s / 2 is 1.25 mm).
  const float solidMove = poseBodiesMeasured(m_time + inDt);
  // The density pass of this step wrote every particle's wall clearance (no particle was added since),
  // against the solids' poses before that move.
  const CollideResult c =
      collide(m_pool, m_prims, 0.5f * m_scene.fluid.spacing, inDt, v, m_store.floats(m_clearance), solidMove);
  ioStatus.projected = c.projected;
  ioStatus.nonFinite = c.nonFinite;
  ioStatus.crossed = c.crossed;
  ioStatus.untracked = c.untracked;
  if (c.projected > 0) ioStatus.flags |= kPenetration;
  if (c.nonFinite > 0) ioStatus.flags |= kNonFinite;
  if (c.untracked > 0) ioStatus.flags |= kWallsUntracked;
}

float World::Impl::chooseTimeStep(float inMaxDt, StepStatus& ioStatus) {
  const Motion motion = measureMotion(m_pool, view());
  const SolverDesc& s = m_scene.solver;
  float stable;
  if (s.type == SolverType::Dfsph) {
    // Incompressible: no sound speed, only the particle's own motion over the step (B&K 2015 sec. 5:
    // CFL on the velocity after the step's acceleration). With |v + a dt| <= v + a dt, the largest dt with
    // dt (v + a dt) <= cfl h is the positive root 2 cfl h / (v + sqrt(v^2 + 4 a cfl h)); any shorter step
    // keeps the bound.
    const float v0 = std::sqrt(motion.maxV2), a0 = std::sqrt(motion.maxA2), reach = s.cfl * m_h;
    const float root = v0 + std::sqrt(v0 * v0 + 4.0f * a0 * reach);
    stable = root > 0.0f ? 2.0f * reach / root : 1e30f;
  } else {
    // Monaghan 1992 / Becker & Teschner 2007 eq. (9): the acoustic CFL with the Tait EOS's local sound
    // speed at the most compressed particle, c = c0 (rho / rho0)^((gamma - 1) / 2): with c0 alone, an
    // impact that compresses fluid against a wall resolves its pressure wave too coarsely and the stiff
    // EOS flings particles off with more energy than they came with.
    const float compression = std::max(1.0f, motion.maxRho / m_scene.fluid.restDensity);
    const float cLocal = m_cs * std::pow(compression, 0.5f * (s.gamma - 1.0f));
    stable = s.cfl * m_h / (cLocal + std::sqrt(motion.maxV2));
  }
  // The force criterion (Monaghan 1992), then every effect's own limit.
  if (motion.maxA2 > 0.0f) stable = std::min(stable, 0.25f * std::sqrt(m_h / std::sqrt(motion.maxA2)));
  for (std::size_t k = 0; k < m_effects.size(); ++k)
    if (m_effectOn[k]) stable = std::min(stable, m_effects[k]->maxTimeStep(m_h));
  return s.type == SolverType::Dfsph ? dfsphTimeStep(inMaxDt, stable, ioStatus) : wcsphTimeStep(inMaxDt, stable, ioStatus);
}

float World::Impl::dfsphTimeStep(float inMaxDt, float inStable, StepStatus& ioStatus) const {
  const SolverDesc& s = m_scene.solver;
  ioStatus.stableDt = inStable;
  if (s.maxTimeStep > inStable) ioStatus.flags |= kDtCapped;
  // The minimum step wins over stability, and says so.
  if (inStable < s.minTimeStep) ioStatus.flags |= kDtBelowMinimum;
  float dt = std::max(std::min({inStable, s.maxTimeStep, inMaxDt}), std::min(s.minTimeStep, inMaxDt));
  // No sliver before a frame time: when the step would leave less than half of itself to go, take half
  // of what remains now instead (both halves are shorter than dt, so still stable). The density solve
  // removes the whole remaining compression within its step, so a sliver turns a 1 % compression into
  // metres per second: a 10 us step left by a stable step 10 us short of the frame flung a particle
  // out of the cup at 10 m/s, and it then held every step at 0.2 ms for 2 s of the pour (measured).
  if (inMaxDt > dt && inMaxDt - dt < 0.5f * dt) dt = 0.5f * inMaxDt;
  return dt;
}

float World::Impl::wcsphTimeStep(float inMaxDt, float inStable, StepStatus& ioStatus) const {
  const SolverDesc& s = m_scene.solver;
  if (!std::isfinite(inStable)) inStable = s.minTimeStep;
  ioStatus.stableDt = inStable;
  if (s.maxTimeStep > inStable) ioStatus.flags |= kDtCapped;
  float dt = std::min({inStable, s.maxTimeStep, inMaxDt});
  if (inStable < s.minTimeStep) {
    ioStatus.flags |= kDtBelowMinimum;
    dt = std::min(s.minTimeStep, inMaxDt);
  }
  return dt;
}

StepStatus World::Impl::step(float inMaxDt, bool inEndsCall) {
  StageTimer timer;
  const Clock::time_point start = Clock::now();
  // 1. Pose bodies: moving colliders take their pose for the start of the step.
  poseBodies(m_time);
  timer.lap(m_times.poseBodies);
  StepStatus s;
  {
    // Small steps: the workers wait for the step's loops instead of sleeping between them.
    const TaskPool::Hold team(m_pool, m_store.size() < TaskPool::kHoldBelow);
    s = m_dfsph ? stepDfsph(inMaxDt, inEndsCall, timer) : stepWcsph(inMaxDt, timer);
  }
  m_time += s.dt;
  m_lastDt = s.dt;
  ++m_steps;
  // Last. Emit: emitters, on bodies the contacts posed for the end of the step, add the fluid that left
  // them during it (the new particles join the next step's sort).
  if (!m_emitters.empty()) emitPass(s.dt);
  timer.lap(m_times.emit);
  ++m_times.steps;
  m_times.total += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return s;
}

void World::Impl::poseBodies(double inT) {
  for (std::size_t k = 0; k < m_prims.size() && k < m_scene.colliders.size(); ++k)
    movePrimitive(m_prims[k], m_scene.colliders[k], inT);
}

float World::Impl::poseBodiesMeasured(double inT) {
  float moved = 0.0f;
  for (std::size_t k = 0; k < m_prims.size() && k < m_scene.colliders.size(); ++k) {
    Primitive& p = m_prims[k];
    if (p.kind != Primitive::Kind::Mesh || !m_scene.colliders[k].motion.active()) continue;
    // A rigid motion moves no point of the field's box farther than its farthest corner.
    const Vec3 o = p.origin, rx = p.rx, ry = p.ry, rz = p.rz;
    movePrimitive(p, m_scene.colliders[k], inT);
    const Vec3 lo = p.mesh->lo(), hi = p.mesh->hi();
    for (int c = 0; c < 8; ++c) {
      const Vec3 q{c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z};
      const Vec3 was = o + rx * q.x + ry * q.y + rz * q.z;
      moved = std::max(moved, length(p.origin + p.toWorld(q) - was));
    }
  }
  return moved;
}

void World::Impl::emitPass(float inDt) {
  for (std::size_t k = 0; k < m_emitters.size(); ++k) {
    const int body = m_scene.emitters[k].collider;
    const uint32_t first = m_store.size();
    m_emitters[k].emit(m_time, inDt, body >= 0 ? &m_prims[body] : nullptr, body >= 0 ? &m_scene.colliders[body] : nullptr,
                       m_prims, 0.5f * m_scene.fluid.spacing, m_store, m_nextId);
    if (m_store.size() > first)
      for (const auto& e : m_effects)
        e->particlesAdded(m_store, first, m_store.size() - first, m_scene.emitters[k].temperature);
  }
}

StepStatus World::Impl::stepWcsph(float inMaxDt, StageTimer& ioTimer) {
  StepStatus status;
  StageTimes& t = m_times;
  // 2. Sort by cell: afterwards every column is in cell order and the grid's runs index it.
  sortByCell();
  ioTimer.lap(t.sort);
  // 3. Density by summation, plus the walls' share.
  computeDensityPass();
  ioTimer.lap(t.density);
  // 4. Pressure from the Tait equation of state.
  const FluidView v = view();
  computePressureTait(m_pool, v, m_scene.fluid.restDensity, m_tait, static_cast<int>(m_scene.solver.gamma));
  ioTimer.lap(t.pressure);
  // 5. Forces: gravity and the symmetric pressure force with the viscosity effects fused into its
  //    neighbour walk, then the other force effects.
  computeForcesPass();
  applyForceEffects(NeighbourSource{m_grid}, /*inSkipFused=*/true);
  ioTimer.lap(t.forces);
  // 6. Time step from the state just computed.
  const float dt = chooseTimeStep(inMaxDt, status);
  status.dt = dt;
  ioTimer.lap(t.timeStep);
  // 7-9. Symplectic Euler, with velocity effects between the two halves.
  integrateVelocity(m_pool, v, dt);
  ioTimer.lap(t.integrate);
  applyVelocityEffects(dt);
  ioTimer.lap(t.velocityEffects);
  integratePosition(m_pool, v, dt);
  ioTimer.lap(t.integrate);
  // 10. Collide: nothing ends the step inside a solid.
  collidePass(dt, status);
  ioTimer.lap(t.collide);
  return status;
}

StepStatus World::Impl::stepDfsph(float inMaxDt, bool inEndsCall, StageTimer& ioTimer) {
  StepStatus status;
  StageTimes& t = m_times;
  const SolverDesc& s = m_scene.solver;
  // 2. Sort by cell.
  sortByCell();
  ioTimer.lap(t.sort);
  // 3. Density and the DFSPH factor of the positions the last step reached.
  const FluidView v = view();
  const WallSet walls = wallSet();
  const DfsphContext ctx{m_pool, m_grid, walls, v, m_scene.fluid.kernel};
  m_dfsph->computeDensityAndFactor(ctx, m_store);
  ioTimer.lap(t.density);
  // 4. Divergence solve (B&K 2017 sec. 4.2), over the step the positions last moved by. A one-iteration
  //    solve before a warm-started density solve leaves its velocity correction to stage 9.
  DivergenceOutcome div;
  if (s.divergenceSolve && m_lastDt > 0.0f) {
    const bool defer = std::min(s.divergenceMaxIterations, s.maxIterations) == 1 && s.warmStart;
    div = m_dfsph->solveDivergence(ctx, m_store, m_lastDt, defer);
    status.divergenceIterations = static_cast<uint32_t>(div.report.iterations);
    m_divergenceIterations += status.divergenceIterations;
    status.divergenceError = div.report.error;
    if (div.report.measured && div.report.error > s.divergenceTolerance) status.flags |= kSolverNotConverged;
  }
  ioTimer.lap(t.divergenceSolve);
  // 5. Forces: gravity and every force effect; the solve's pair list serves their neighbour sums while
  //    its velocity records are current.
  setAcceleration(m_pool, v, m_scene.gravity);
  applyForceEffects(NeighbourSource{m_grid, div.recordsCurrent ? m_dfsph->listedPairs() : ListedPairs{}}, false);
  ioTimer.lap(t.forces);
  // 6. Time step.
  const float dt = chooseTimeStep(inMaxDt, status);
  status.dt = dt;
  ioTimer.lap(t.timeStep);
  // 7-8. Predicted velocities v* = v + dt a, then velocity effects.
  integrateVelocity(m_pool, v, dt);
  ioTimer.lap(t.integrate);
  applyVelocityEffects(dt);
  ioTimer.lap(t.velocityEffects);
  // 9. Density solve (B&K 2017 sec. 4.1): correct v* so that the step ends at rho0, first applying what
  //    stage 4 deferred.
  const SolveReport r = m_dfsph->solveDensity(ctx, m_store, dt, div);
  status.densityIterations = static_cast<uint32_t>(r.iterations);
  m_densityIterations += status.densityIterations;
  status.densityError = r.error;
  if (r.measured && r.error > s.densityTolerance) status.flags |= kSolverNotConverged;
  // The step that ends a call leaves the pressure column averaged over the call's steps and over the
  // neighbours, for readers.
  if (dt >= inMaxDt && inEndsCall) m_dfsph->averagePressure(ctx, m_store);
  ioTimer.lap(t.densitySolve);
  // 10-11. Move and collide.
  integratePosition(m_pool, v, dt);
  ioTimer.lap(t.integrate);
  collidePass(dt, status);
  ioTimer.lap(t.collide);
  return status;
}

StepStatus World::Impl::advanceTo(double inTime, const std::atomic<bool>* inStop) {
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
    const bool halve = m_lastDt > 0.0f && request > m_lastDt * (1.0 + kLandingSlack) && request < 2.0 * m_lastDt;
    if (halve) request *= 0.5;
    const StepStatus s = step(static_cast<float>(request), !halve);
    all.flags |= s.flags;
    all.projected += s.projected;
    all.nonFinite += s.nonFinite;
    all.crossed += s.crossed;
    all.untracked += s.untracked;
    all.densityIterations += s.densityIterations;
    all.divergenceIterations += s.divergenceIterations;
    all.densityError = s.densityError;
    all.divergenceError = s.divergenceError;
    all.dt = s.dt;
    all.stableDt = s.stableDt;
    if (s.dt <= 0.0f) break;  // cannot progress (zero minimum step): report rather than spin
    // A stop request ends the call between steps; what remains to inTime depends only on the state.
    if (inStop && inStop->load(std::memory_order_relaxed)) return all;
  }
  if (m_time > inTime - 1e-9) m_time = std::max(m_time, inTime);
  return all;
}

}  // namespace sph
