// WCSPH and DFSPH step benchmarks: one whole step at N = 10k, 100k, 1M on 1 and 2 threads, with the per-stage split
// (StageTimes::kStages, one counter each) in ms per step, the step
// size, wall time per simulated time and DFSPH's iteration counts; and the cost
// of optional effects, including "none" (an unlisted effect costs nothing: same time, fewer bytes).
//
// The scene: a dam-break column (2 : 1 : 1 block at spacing 1 cm) in an open box, advanced 20 steps
// before timing so the state is moving and the sort is not trivially presorted.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <string>

#include <algorithm>
#include <cmath>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph::bench {
namespace {

SceneDesc damBreakScene(uint32_t inN, std::vector<EffectDesc> inEffects, KernelType inKernel, SolverType inSolver,
                        bool inPairLists) {
  SceneDesc s;
  s.solver.type = inSolver;
  s.solver.pairLists = inPairLists;
  s.fluid.kernel = inKernel;
  s.name = "bench_dam_break";
  const float spacing = 0.01f;
  // Block a x a x 2a holding ~inN particles.
  const float a = spacing * std::cbrt(float(inN) / 2.0f);
  s.fluid.spacing = spacing;
  s.blocks.push_back({{0, 0, 0}, {a, a, 2.0f * a}, {0, 0, 0}});
  ColliderDesc box;
  box.type = ColliderType::OpenBox;
  box.min = {0, 0, 0};
  box.max = {4.0f * a, a, 3.0f * a};
  box.thickness = 2.0f * spacing;
  s.colliders.push_back(box);
  s.effects = std::move(inEffects);
  return s;
}

/// Bytes the heap holds now (glibc's mallinfo2: small blocks plus mmapped ones).
std::size_t heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

void runStep(benchmark::State& ioState, std::vector<EffectDesc> inEffects,
             KernelType inKernel = KernelType::CubicSpline, SolverType inSolver = SolverType::Wcsph,
             bool inPairLists = true) {
  const uint32_t n = static_cast<uint32_t>(ioState.range(0));
  const std::size_t heapBefore = heapInUse();
  auto created = World::create(damBreakScene(n, std::move(inEffects), inKernel, inSolver, inPairLists),
                               static_cast<int>(ioState.range(1)));
  if (!created) {
    ioState.SkipWithError(created.message().c_str());
    return;
  }
  World& w = *created.value();
  for (int k = 0; k < 20; ++k) w.step(1.0f);
  w.resetStageTimes();
  double simulated = 0, densityIt = 0, divergenceIt = 0;
  for (auto _ : ioState) {
    const StepStatus st = w.step(1.0f);
    simulated += st.dt;
    densityIt += st.densityIterations;
    divergenceIt += st.divergenceIterations;
  }
  const StageTimes& t = w.stageTimes();
  const double steps = std::max<double>(1, double(t.steps));
  ioState.counters["particles"] = w.particles().size();
  ioState.counters["ns_per_particle_step"] = 1e6 * t.total / steps / w.particles().size();
  ioState.counters["dt_ms"] = 1e3 * simulated / steps;
  // Wall milliseconds per simulated millisecond: what a step's size buys (DFSPH's steps are larger).
  ioState.counters["wall_per_sim"] = simulated > 0 ? 1e-3 * t.total / simulated : 0.0;
  ioState.counters["density_iters"] = densityIt / steps;
  ioState.counters["divergence_iters"] = divergenceIt / steps;
  // One counter per stage, named as StageTimes::kStages names them ("density solve" -> density_solve_ms).
  for (const StageTimes::Stage& s : StageTimes::kStages) {
    std::string name = s.name;
    std::replace(name.begin(), name.end(), ' ', '_');
    ioState.counters[name + "_ms"] = t.*s.field / steps;
  }
  ioState.counters["store_MiB"] = double(w.particles().bytes()) / (1024.0 * 1024.0);
  // Everything the world holds after its steps (columns, grid, pair list, solver scratch), per particle.
  ioState.counters["bytes_per_particle"] = double(heapInUse() - heapBefore) / w.particles().size();
}

void BM_WcsphStep(benchmark::State& ioState) { runStep(ioState, {{"viscosity", {{"nu", 0.002f}}}}); }
void BM_WcsphStepWendland(benchmark::State& ioState) {
  runStep(ioState, {{"viscosity", {{"nu", 0.002f}}}}, KernelType::WendlandC2);
}
void BM_DfsphStep(benchmark::State& ioState) {
  runStep(ioState, {{"viscosity", {{"nu", 0.002f}}}}, KernelType::CubicSpline, SolverType::Dfsph);
}
/// The same DFSPH step with its iterations walking the cells instead of the density pass's pair lists.
void BM_DfsphStepCellWalk(benchmark::State& ioState) {
  runStep(ioState, {{"viscosity", {{"nu", 0.002f}}}}, KernelType::CubicSpline, SolverType::Dfsph, false);
}
void BM_WcsphStepNoEffects(benchmark::State& ioState) { runStep(ioState, {}); }
void BM_WcsphStepXsph(benchmark::State& ioState) { runStep(ioState, {{"xsph", {}}}); }
void BM_WcsphStepViscosityXsph(benchmark::State& ioState) {
  runStep(ioState, {{"viscosity", {{"nu", 0.002f}}}, {"xsph", {}}});
}

void minStat(benchmark::internal::Benchmark* ioB) {
  ioB->Unit(benchmark::kMillisecond)->UseRealTime()->ArgNames({"N", "threads"});
  ioB->ComputeStatistics("min", [](const std::vector<double>& inV) { return *std::min_element(inV.begin(), inV.end()); });
}

void sizes(benchmark::internal::Benchmark* ioB) {
  for (int threads : {1, 2})
    for (int n : {10000, 100000, 1000000}) ioB->Args({n, threads});
  minStat(ioB);
}

void effectSizes(benchmark::internal::Benchmark* ioB) {
  ioB->Args({100000, 2});
  minStat(ioB);
}

BENCHMARK(BM_WcsphStep)->Apply(sizes);
BENCHMARK(BM_DfsphStep)->Apply(sizes);
BENCHMARK(BM_DfsphStepCellWalk)->Apply(sizes);
BENCHMARK(BM_WcsphStepWendland)->Apply(effectSizes);
BENCHMARK(BM_WcsphStepNoEffects)->Apply(effectSizes);
BENCHMARK(BM_WcsphStepXsph)->Apply(effectSizes);
BENCHMARK(BM_WcsphStepViscosityXsph)->Apply(effectSizes);

}  // namespace
}  // namespace sph::bench
