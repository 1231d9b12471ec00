// Neighbour search benchmarks: sort + table rebuild, the full pair-visiting pass, and
// both together, for a fluid block (radius 2x spacing, ~33 neighbours) over N and thread count.
//
// Counters: per_particle and per_pair are *seconds* per particle (per neighbour pair) per iteration, shown
// with an SI prefix (25n = 25 ns). candidates_per_particle is how many pairs the distance test examined.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "core/parallel.h"
#include "fluid_block.h"
#include "grid/cell_grid.h"
#include "grid/pair_sum.h"

namespace sph::bench {
namespace {

constexpr float kSpacing = 0.01f;

struct Fixture {
  TaskPool pool;
  ParticleStore store;
  CellGrid grid;
  std::vector<float> sum;
  std::vector<uint32_t> count;
  Fixture(uint32_t inN, int inThreads, NeighborMode inMode) : pool(inThreads) {
    makeFluidBlock(store, inN, kSpacing);
    grid.setRadius(2.0f * kSpacing);
    grid.setMode(inMode);
    sum.resize(store.capacity());
    count.resize(store.capacity());
    rebuild();
  }
  void rebuild() {
    grid.rebuild(pool, store.floats(ParticleStore::kPosX), store.floats(ParticleStore::kPosY),
                 store.floats(ParticleStore::kPosZ), store.size());
    store.permute(pool, grid.permutation());
  }
  template <class F>
  void pairs() {
    pairSum<F>(pool, grid, store.floats(ParticleStore::kPosX), store.floats(ParticleStore::kPosY),
               store.floats(ParticleStore::kPosZ), store.size(), {sum.data(), count.data()});
  }
  template <class F>
  void pairsGathered() {
    pairSumGathered<F>(pool, grid, store.floats(ParticleStore::kPosX), store.floats(ParticleStore::kPosY),
                       store.floats(ParticleStore::kPosZ), store.size(), {sum.data(), count.data()});
  }
  void report(benchmark::State& ioState) {
    pairs<simd::FloatW>();
    double totalPairs = 0, candidates = 0;
    RunCache cache(grid);
    const float* x = store.floats(ParticleStore::kPosX);
    const float* y = store.floats(ParticleStore::kPosY);
    const float* z = store.floats(ParticleStore::kPosZ);
    for (uint32_t i = 0; i < store.size(); ++i) {
      totalPairs += count[i];
      candidates += cache.runsAt(i, x[i], y[i], z[i]).candidates();
    }
    const double n = store.size();
    using benchmark::Counter;
    ioState.counters["per_particle"] = Counter(n, Counter::kIsIterationInvariantRate | Counter::kInvert);
    ioState.counters["per_pair"] = Counter(totalPairs, Counter::kIsIterationInvariantRate | Counter::kInvert);
    ioState.counters["neighbors_per_particle"] = totalPairs / n;
    ioState.counters["candidates_per_particle"] = candidates / n;
    ioState.counters["threads"] = pool.threadCount();
  }
};

void BM_SortRebuild(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) f.rebuild();
  f.report(ioState);
}

void BM_PairPass(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) f.pairs<simd::FloatW>();
  f.report(ioState);
}

void BM_PairPassGathered(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) f.pairsGathered<simd::FloatW>();
  f.report(ioState);
}

void BM_RebuildPlusPairPassGathered(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) {
    f.rebuild();
    f.pairsGathered<simd::FloatW>();
  }
  f.report(ioState);
}

void BM_RebuildPlusPairPass(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) {
    f.rebuild();
    f.pairs<simd::FloatW>();
  }
  f.report(ioState);
}

// The same pass at width 1: what SIMD buys.
void BM_PairPassScalar(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)), NeighborMode::Exact);
  for (auto _ : ioState) f.pairs<simd::Float1>();
  f.report(ioState);
}

// The same-cell-only search: what it saves (its error is measured by the accuracy sweep).
void BM_PairPassSameCellOnly(benchmark::State& ioState) {
  Fixture f(static_cast<uint32_t>(ioState.range(0)), static_cast<int>(ioState.range(1)),
            NeighborMode::SameCellOnly);
  for (auto _ : ioState) f.pairs<simd::FloatW>();
  f.report(ioState);
}

void sizesAndThreads(benchmark::internal::Benchmark* ioB) {
  for (int threads : {1, 2})
    for (int n : {10000, 50000, 200000, 1000000}) ioB->Args({n, threads});
  ioB->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
  // PROFILING.md quotes the minimum over repetitions: the least-disturbed run on a shared machine.
  ioB->ComputeStatistics("min", [](const std::vector<double>& inV) { return *std::min_element(inV.begin(), inV.end()); });
}

BENCHMARK(BM_SortRebuild)->Apply(sizesAndThreads);
BENCHMARK(BM_PairPass)->Apply(sizesAndThreads);
BENCHMARK(BM_RebuildPlusPairPass)->Apply(sizesAndThreads);
BENCHMARK(BM_PairPassGathered)->Apply(sizesAndThreads);
BENCHMARK(BM_RebuildPlusPairPassGathered)->Apply(sizesAndThreads);
BENCHMARK(BM_PairPassScalar)->Apply(sizesAndThreads);
BENCHMARK(BM_PairPassSameCellOnly)->Apply(sizesAndThreads);

}  // namespace
}  // namespace sph::bench
