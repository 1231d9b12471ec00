// The pour, simulation only (no rendering): scenes/pour.json from start to end on 2 threads, one
// iteration per variant (a whole pour is seconds of wall time). Counters: simulated seconds per wall
// second over the whole pour (the real-time target is >= 1), particles at the end and how many are in
// the cup (inside its inner radius, below its rim), steps, mean step, and ms per step by stage. The
// variant pair_lists:0 runs DFSPH's iterations by walking the cells, for the before/after; air:0 leaves
// out the heat and steam effects the scene lists, so the difference is what the hot tea's air costs;
// tension:0 leaves out the surface_tension and adhesion it lists, so the difference is what they cost.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <chrono>
#include <cmath>

#include "io/scene_loader.h"
#include "colliders/collider.h"
#include "core/parallel.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph::bench {
namespace {

void BM_Pour(benchmark::State& ioState) {
  auto scene = loadScene(std::string(SPH_SCENES_DIR) + "/pour.json");
  if (!scene) return ioState.SkipWithError(scene.message().c_str());
  scene.value().solver.pairLists = ioState.range(0) != 0;
  if (ioState.range(1) == 0)
    std::erase_if(scene.value().effects, [](const EffectDesc& inE) { return inE.type == "heat" || inE.type == "steam"; });
  if (ioState.range(2) == 0)
    std::erase_if(scene.value().effects,
                  [](const EffectDesc& inE) { return inE.type == "surface_tension" || inE.type == "adhesion"; });
  double wall = 0, simulated = 0;
  uint32_t inCup = 0, spilled = 0, particles = 0;
  double densityIterations = 0, divergenceIterations = 0;
  StageTimes t;
  for (auto _ : ioState) {
    auto created = World::create(scene.value(), 2);
    if (!created) return ioState.SkipWithError(created.message().c_str());
    World& w = *created.value();
    const auto start = std::chrono::steady_clock::now();
    w.advanceTo(scene.value().duration);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated = w.time();
    t = w.stageTimes();
    const FrameStats fs = w.stats();
    densityIterations = double(fs.densityIterations);
    divergenceIterations = double(fs.divergenceIterations);
    // The teacup stands at the origin: inner radius 30-38 mm, rim at z = 61.5 mm.
    const ParticleStore& p = w.particles();
    particles = p.size();
    inCup = spilled = 0;
    for (uint32_t i = 0; i < p.size(); ++i) {
      const float x = p.floats(ParticleStore::kPosX)[i], y = p.floats(ParticleStore::kPosY)[i],
                  z = p.floats(ParticleStore::kPosZ)[i];
      const bool cup = std::sqrt(x * x + y * y) < 0.04f && z > 0.0f && z < 0.0615f;
      inCup += cup ? 1 : 0;
      spilled += !cup && z < 0.01f ? 1 : 0;  // on the table; the rest is still in flight
    }
  }
  const double steps = std::max<double>(1, double(t.steps));
  ioState.counters["sim_per_wall"] = wall > 0 ? simulated / wall : 0;
  ioState.counters["particles"] = particles;
  ioState.counters["in_cup"] = inCup;
  ioState.counters["spilled"] = spilled;
  ioState.counters["steps"] = double(t.steps);
  // The work apart from the machine's speed: DFSPH iterations per step (each one two neighbour passes).
  ioState.counters["density_iters"] = densityIterations / steps;
  ioState.counters["divergence_iters"] = divergenceIterations / steps;
  ioState.counters["dt_ms"] = 1e3 * simulated / steps;
  ioState.counters["step_ms"] = t.total / steps;
  // One counter per stage, named as StageTimes::kStages names them ("density solve" -> density_solve_ms).
  for (const StageTimes::Stage& s : StageTimes::kStages) {
    std::string name = s.name;
    std::replace(name.begin(), name.end(), ' ', '_');
    ioState.counters[name + "_ms"] = t.*s.field / steps;
  }
}

BENCHMARK(BM_Pour)
    ->Args({1, 1, 1})
    ->Args({1, 0, 1})
    ->Args({0, 1, 1})
    ->Args({1, 1, 0})
    ->ArgNames({"pair_lists", "air", "tension"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace sph::bench
