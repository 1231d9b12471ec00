// DFSPH's divergence and density solves (see dfsph_solver.h for the scheme and its sources).
#include "pressure/dfsph_solver.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "passes/dfsph_passes.h"
#include "passes/wall_term.h"

namespace sph {

namespace {
/// The largest |grad W| over the support, sampled finely (4 096 points), with 1 % to spare.
template <class K>
float largestKernelGradient(const K& inKernel) {
  float top = 0.0f;
  for (int k = 1; k <= 4096; ++k) {
    const float r = inKernel.h * float(k) / 4096.0f;
    top = std::max(top, std::abs(inKernel.gradScale(simd::Float1(r)).v) * r);
  }
  return 1.01f * top;
}
}  // namespace

DfsphSolver::DfsphSolver(ParticleStore& ioStore, const SolverDesc& inDesc, float inExpectedNeighbours)
    : m_desc(inDesc),
      // SPlisHSPlasH skips the divergence solve below 20 of ~33 neighbours in 3D (a surface particle's
      // divergence is not a compression); the same fraction of a full neighbourhood here.
      m_minNeighbours(0.6f * inExpectedNeighbours) {
  m_alpha = ioStore.addColumn("dfsph_alpha", ColumnKind::Float, Persistence::Scratch);
  m_neighbours = ioStore.addColumn("dfsph_neighbours", ColumnKind::Float, Persistence::Scratch);
  m_delta = ioStore.addColumn("dfsph_delta", ColumnKind::Float, Persistence::Scratch);
  m_fluidDrho = ioStore.addColumn("dfsph_fluid_drho", ColumnKind::Float, Persistence::Scratch);
  m_kappa = ioStore.addColumn("dfsph_kappa", ColumnKind::Float, Persistence::Persistent);
  // The divergence solve's P is kept (and moved by every sort) only for its own warm start.
  if (inDesc.divergenceWarmStart) m_kappaV = ioStore.addColumn("dfsph_kappa_v", ColumnKind::Float, Persistence::Persistent);
}

void DfsphSolver::computeDensityAndFactor(const DfsphContext& inCtx, ParticleStore& ioStore) {
  using F = simd::FloatW;
  const FluidView& v = inCtx.view;
  float* alpha = ioStore.floats(m_alpha);
  float* count = ioStore.floats(m_neighbours);
  const WallSet& walls = inCtx.walls;
  auto wall = [&](uint32_t inI, Vec3& outGrad) {
    Vec3 grad;
    float clearance;
    const float phi = wallTerm(walls, v.x[inI], v.y[inI], v.z[inI], grad, clearance);
    if (walls.clearance) walls.clearance[inI] = clearance;
    v.wgx[inI] = grad.x;
    v.wgy[inI] = grad.y;
    v.wgz[inI] = grad.z;
    outGrad = grad * walls.rho0;
    return walls.rho0 * phi;
  };
  auto out = [&](uint32_t inI, float inRho, float inAlpha, float inCount) {
    v.rho[inI] = inRho;
    alpha[inI] = inAlpha;
    count[inI] = inCount;
    v.vol[inI] = v.m[inI] / inRho;
  };
  m_recordsCurrent = false;
  m_fluidDrhoCurrent = false;
  // Pair lists for the iterations, unless disabled or past the float-encoded offset's exact range (the
  // list stores 4 j, exact in a float below 2^24).
  const bool lists = m_desc.pairLists && v.n < (1u << 22);
  m_pairs.count = 0;
  // Padded like the store's columns: the cell walk loads whole batches past the last particle.
  if (m_index.size() < std::size_t(v.n) + simd::kWidthW) {
    const std::size_t from = m_index.size();
    m_index.resize(std::size_t(v.n) + v.n / 2 + simd::kWidthW);
    for (std::size_t i = from; i < m_index.size(); ++i) m_index[i] = static_cast<float>(4 * i);
  }
  PairList* pairs = lists ? &m_pairs : nullptr;
  if (lists) {
    // The fixed-point step of G_ij: the largest |m_j grad W| in 32 767 steps.
    if (m_gradRadius != inCtx.grid.radius() || m_gradKernel != inCtx.kernel) {
      m_gradRadius = inCtx.grid.radius();
      m_gradKernel = inCtx.kernel;
      m_maxGrad = inCtx.kernel == KernelType::CubicSpline ? largestKernelGradient(CubicSpline(m_gradRadius))
                                                          : largestKernelGradient(WendlandC2(m_gradRadius));
    }
    float maxMass = 0.0f;
    for (uint32_t i = 0; i < v.n; ++i) maxMass = std::max(maxMass, v.m[i]);
    m_pairs.gStep = maxMass > 0.0f ? maxMass * m_maxGrad / 32767.0f : 1.0f;
  }
  if (inCtx.kernel == KernelType::CubicSpline) {
    dfsphDensityAndFactor<F>(inCtx.pool, inCtx.grid, CubicSpline(inCtx.grid.radius()), v, m_index.data(), wall, out, pairs);
  } else {
    dfsphDensityAndFactor<F>(inCtx.pool, inCtx.grid, WendlandC2(inCtx.grid.radius()), v, m_index.data(), wall, out, pairs);
  }
}

template <class K>
SolveReport DfsphSolver::solve(const DfsphContext& inCtx, ParticleStore& ioStore, const K& inKernel, float inDt,
                               bool inDivergence) {
  using F = simd::FloatW;
  const FluidView& v = inCtx.view;
  const float* alpha = ioStore.floats(m_alpha);
  const float* count = ioStore.floats(m_neighbours);
  float* delta = ioStore.floats(m_delta);
  float* fluidDrho = ioStore.floats(m_fluidDrho);
  // A divergence solve without its warm start needs no P at all: only its increments move v.
  const bool keepP = !inDivergence || m_desc.divergenceWarmStart;
  float* stored = keepP ? ioStore.floats(inDivergence ? m_kappaV : m_kappa) : nullptr;
  const float rho0 = inCtx.walls.rho0;
  const float dt = inDt, invDt = 1.0f / inDt, invDt2 = invDt * invDt;
  const float minNeighbours = m_minNeighbours;
  const uint32_t n = v.n;
  const bool warm = inDivergence ? m_desc.divergenceWarmStart : m_desc.warmStart;
  const auto takesPart = [&](uint32_t inI) { return !inDivergence || count[inI] >= minNeighbours; };

  // The source term of particle i under the current velocities: the predicted compression
  // rho* - rho0 = rho - rho0 + dt D rho / Dt, or dt D rho / Dt for the divergence solve.
  const auto sourceOf = [&](uint32_t inI, float inDrho) {
    if (!takesPart(inI)) return 0.0f;
    return inDivergence ? dt * inDrho : v.rho[inI] - rho0 + dt * inDrho;
  };
  // P, the pressure of this solve (p / rho^2). Warm start (B&K 2017 sec. 4.3, as SPlisHSPlasH applies
  // it): particles that the current velocities compress start from half their last pressure, the rest
  // from zero. The half, and the restriction to compressed particles, let pressure that is no longer
  // needed decay; the iterations below only add pressure, so without them it would only ever grow.
  // Across a change of step the last P is scaled by min(1, (dt_last / dt)^k), k = 2 (density) or 1
  // (divergence): the part of P that removes a compression scales so (SPlisHSPlasH stores P dt^k), but
  // that scaling would raise P when the step shrinks, which is exactly when an impact is under way.
  // Measured on dam breaks: P alone let a short step (landing on a frame time) hand the next, longer
  // step its pressure in full (17 J gained in 40 ms, particles at 24 m/s); P dt^2 alone flung fluid over
  // the tank's 1.2 m walls when the step shrank at impact. The capped scale does neither.
  float& lastDt = inDivergence ? m_lastDivergenceDt : m_lastDensityDt;
  const float ratio = lastDt > 0.0f ? std::min(1.0f, lastDt / dt) : 0.0f;
  const float warmScale = inDivergence ? ratio : ratio * ratio;
  lastDt = dt;
  std::vector<float>& pressure = m_pressure;
  if (keepP) pressure.assign(n, 0.0f);
  // The two sums of an iteration: over the pair list when the density pass built one for these
  // positions, else by walking the cells (the reference path, and the one for huge counts).
  const bool listed = m_pairs.count == n && n > 0;
  // The listed passes read the neighbours' velocities as 16-byte records, kept beside vx, vy, vz; the
  // fourth field is the volume, for the effects that read the records after the solve.
  if (listed) {
    m_vxyz.resize(4 * std::size_t(n));
    float* rec = m_vxyz.data();
    inCtx.pool.parallelFor(n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t i = inBegin; i < inEnd; ++i)
        rec[4 * i] = v.vx[i], rec[4 * i + 1] = v.vy[i], rec[4 * i + 2] = v.vz[i], rec[4 * i + 3] = v.vol[i];
    });
  }
  auto densityChange = [&](const auto& inOut) {
    if (listed) dfsphDensityChangeListed<simd::FloatP>(inCtx.pool, m_pairs, rho0, v, m_vxyz.data(), inOut);
    else dfsphDensityChange<F>(inCtx.pool, inCtx.grid, inKernel, rho0, v, inOut);
  };
  auto pressureVelocity = [&](const float* inP, float inDt, float* ioSum = nullptr) {
    if (listed) dfsphPressureVelocityListed<simd::FloatP>(inCtx.pool, m_pairs, rho0, inDt, inP, v, m_vxyz.data(), ioSum);
    else dfsphPressureVelocity<F>(inCtx.pool, inCtx.grid, inKernel, rho0, inDt, inP, v, ioSum);
  };
  // A divergence solve of one iteration leaves its velocity pass to this one's warm start: the pass is
  // linear in P and independent of v, so the two increments go in one pass, v -= dt_v [P_v terms] +
  // dt [P terms], with P_v dt_v / dt added to this solve's first increment (B&K's order otherwise: only
  // the force effects and the CFL step, between the two solves, see v without the divergence increment).
  // The divergence solve defers only when this solve is warm-started, so the warm start always takes it.
  const float pendingScale = inDivergence ? 0.0f : m_pendingDt / dt;
  m_pendingDt = 0.0f;
  if (warm) {
    const auto warmStart = [&](uint32_t inI, float inDrho) {
      const float last = stored[inI] * warmScale;
      pressure[inI] = sourceOf(inI, inDrho) > 0.0f ? 0.5f * last : 0.0f;
      delta[inI] = pendingScale > 0.0f ? pressure[inI] + pendingScale * delta[inI] : pressure[inI];
    };
    const auto warmStartBlock = [&](uint32_t inBegin, uint32_t inEnd, const float* inDrho) {
      for (uint32_t i = inBegin; i < inEnd; ++i) warmStart(i, inDrho[i - inBegin]);
    };
    if (!inDivergence && m_fluidDrhoCurrent) {
      // Which particles v* compresses, without a pass: the fluid's share of D rho / Dt as the divergence
      // solve left it plus the wall's under v*. Between the two, v changed by dt a; gravity, uniform,
      // adds nothing to the fluid's share (v_i - v_j), so only the force effects' part is left out.
      inCtx.pool.parallelFor(n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
        for (uint32_t i = inBegin; i < inEnd; ++i) warmStart(i, fluidDrho[i] + wallDensityChange(v, i, rho0));
      });
    } else {
      densityChange(warmStartBlock);
    }
    pressureVelocity(delta, dt);
  }

  const int minIterations = inDivergence ? 1 : 2;
  const int maxIterations = inDivergence ? std::min(m_desc.divergenceMaxIterations, m_desc.maxIterations) : m_desc.maxIterations;
  const float tolerance = inDivergence ? m_desc.divergenceTolerance : m_desc.densityTolerance;
  // One sum per list sub-block (a cell-walk block covers several, all on its thread), each on a cache
  // line of its own: the threads add to neighbouring sums on every particle.
  struct alignas(64) BlockSum {
    double value = 0.0;
  };
  std::vector<BlockSum> blockError(TaskPool::blockCount(n, kListBlock));
  SolveReport report;
  for (;;) {
    std::fill(blockError.begin(), blockError.end(), BlockSum{});
    // Each particle's increment is its remaining compression over its factor (B&K 2017 eq. 11);
    // an expanded particle adds nothing (the clamp rho* >= rho0 that keeps a free surface free). One
    // block at a time, each solve's loop compiled apart and free of branches (sourceOf's, spelt out).
    auto source = [&](uint32_t inBegin, uint32_t inEnd, const float* inDrho) {
      alignas(64) float positive[kListBlock];
      auto run = [&](auto inDiv) {
        for (uint32_t i = inBegin; i < inEnd; ++i) {
          const float drho = inDrho[i - inBegin];
          float s;
          if constexpr (decltype(inDiv)::value) {
            fluidDrho[i] = drho - wallDensityChange(v, i, rho0);
            s = count[i] >= minNeighbours ? dt * drho : 0.0f;
          } else {
            s = v.rho[i] - rho0 + dt * drho;
          }
          const float sPos = std::max(s, 0.0f);
          delta[i] = sPos * alpha[i] * invDt2;
          positive[i - inBegin] = sPos;
        }
      };
      if (inDivergence) run(std::true_type{});
      else run(std::false_type{});
      // The error in four chains (one chain of double additions took a tenth of the pass; the order is
      // fixed by the block, so the sum is the same on any thread count).
      double sum[4] = {0.0, 0.0, 0.0, 0.0};
      const uint32_t count4 = (inEnd - inBegin) / 4 * 4;
      for (uint32_t k = 0; k < count4; k += 4)
        for (int c = 0; c < 4; ++c) sum[c] += positive[k + c];
      for (uint32_t k = count4; k < inEnd - inBegin; ++k) sum[0] += positive[k];
      blockError[inBegin / kListBlock].value += (sum[0] + sum[1]) + (sum[2] + sum[3]);
    };
    densityChange(source);
    double sum = 0;
    for (const BlockSum& e : blockError) sum += e.value;
    report.error = n > 0 ? static_cast<float>(sum / (double(n) * rho0)) : 0.0f;
    if ((report.iterations >= minIterations && report.error <= tolerance) || report.iterations >= maxIterations)
      break;
    // The divergence solve's last iteration at a cap of one leaves its velocity pass to the density
    // solve (see pendingScale above), which then always follows in the step.
    const bool defer = inDivergence && maxIterations == 1 && m_desc.warmStart;
    // P += the increment, inside the velocity pass (per block, after its particles). As a loop of its own
    // it ran on one thread while the other waited; in the sixth session, with per-particle adds inside
    // the pass, it had measured 8 % slower (PROFILING.md, fourteenth session).
    if (defer) {
      m_pendingDt = dt;
      if (keepP) {
        inCtx.pool.parallelFor(n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
          for (uint32_t i = inBegin; i < inEnd; ++i) pressure[i] += delta[i];
        });
      }
    } else {
      pressureVelocity(delta, dt, keepP ? pressure.data() : nullptr);
    }
    ++report.iterations;
    // At the divergence solve's own cap no iteration can follow, so the pass that would measure this
    // one's result is skipped: the report keeps the error before it (and raises no flag). At a cap of one
    // (the pour) that saves a density-change pass per step (PROFILING.md, twelfth session); the density
    // solve's warm start then reads the fluid share of D rho / Dt from before this iteration. The density
    // solve always measures, so reaching its cap is reported.
    if (inDivergence && report.iterations >= maxIterations) {
      report.measured = false;
      break;
    }
  }

  m_recordsCurrent = listed;
  m_fluidDrhoCurrent = inDivergence;
  // Keep P for the next step's warm start; the density solve also reports the pressure p = P rho^2.
  if (!keepP) return report;
  inCtx.pool.parallelFor(n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      stored[i] = pressure[i];
      if (!inDivergence) {
        v.p[i] = pressure[i] * v.rho[i] * v.rho[i];
        v.pOverRho2[i] = pressure[i];
      }
    }
  });
  return report;
}

SolveReport DfsphSolver::solveDivergence(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt) {
  if (inCtx.kernel == KernelType::CubicSpline) return solve(inCtx, ioStore, CubicSpline(inCtx.grid.radius()), inDt, true);
  return solve(inCtx, ioStore, WendlandC2(inCtx.grid.radius()), inDt, true);
}

SolveReport DfsphSolver::solveDensity(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt) {
  if (inCtx.kernel == KernelType::CubicSpline) return solve(inCtx, ioStore, CubicSpline(inCtx.grid.radius()), inDt, false);
  return solve(inCtx, ioStore, WendlandC2(inCtx.grid.radius()), inDt, false);
}

}  // namespace sph
