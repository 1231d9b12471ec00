// Renderer benchmarks on Mesa's llvmpipe (a CPU rasteriser: these are not GPU figures).
//   BM_UploadRing / BM_UploadBufferSubData: moving N particles' instance data to GL per frame, through the
//     persistently mapped ring (written in place, in parallel) versus the classic copy into a staging
//     vector then glNamedBufferSubData. Each iteration also draws one instance so the data is consumed.
//   BM_Frame: one whole 1280x720 frame (clear, spheres, walls, readback excluded) at N = 10k, 100k, 1M
//     for impostors and for icospheres (subdivision level 1, 80 triangles each).
//   BM_TeaFrame: the realistic look's whole 1280x720 frame at N = 10k and 100k, realtime and offline
//     presets, with each pass's time (glFinish between passes) as counters in milliseconds.
//   BM_PourFrame: the pour itself (scenes/pour.json) 4 s in, through its own camera, both presets, with
//     and without its steam: what the steam's passes cost in the demo.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <vector>

#include "io/scene_loader.h"
#include "scene/scene_renderer.h"

namespace sph::gl {
namespace {

struct Bed {
  std::unique_ptr<Context> ctx;
  std::unique_ptr<World> world;
  std::unique_ptr<SceneRenderer> renderer;
  bool ok = false;
  Bed(uint32_t inN, int inIcoLevel) {
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    auto c = Context::createHeadless(1280, 720, false);
    if (!c) return;
    ctx = std::move(c.value());
    SceneDesc s;
    const float side = 1.0f, spacing = side / std::cbrt(float(inN));
    s.fluid.spacing = spacing;
    s.blocks.push_back({{0, 0, 0}, {side, side, side}, {0, 0, 0}});
    ColliderDesc box;
    box.type = ColliderType::OpenBox;
    box.min = {0, 0, 0};
    box.max = {side, side, 1.5f * side};
    box.thickness = 0.05f;
    s.colliders.push_back(box);
    auto w = World::create(s, 2);
    if (!w) return;
    world = std::move(w.value());
    auto r = SceneRenderer::create(*world, inIcoLevel);
    if (!r) return;
    renderer = std::move(r.value());
    ok = true;
  }
};

void BM_UploadRing(benchmark::State& ioState) {
  Bed bed(uint32_t(ioState.range(0)), 1);
  if (!bed.ok) return ioState.SkipWithError("no EGL context");
  TaskPool pool(2);
  SphereRenderer& spheres = bed.renderer->spheres();
  const SphereFrame frame{glm::mat4(1), glm::mat4(1), 0.001f, {0, 1}, SphereMode::Impostor};
  // Warm-up: create the ring and touch every region's pages once, outside the timing.
  for (int k = 0; k < 3; ++k) {
    const MappedRing::Region r = spheres.acquire(bed.world->particles().size());
    SphereRenderer::writeInstances(pool, bed.world->particles(), ColourBy::Speed, r.bytes);
    spheres.draw(frame, r, 1);
  }
  glFinish();
  for (auto _ : ioState) {
    const MappedRing::Region r = spheres.acquire(bed.world->particles().size());
    SphereRenderer::writeInstances(pool, bed.world->particles(), ColourBy::Speed, r.bytes);
    spheres.draw(frame, r, 1);
  }
  glFinish();
  ioState.counters["particles"] = bed.world->particles().size();
  ioState.counters["ring_waits"] = double(spheres.ring().waits());
}

void BM_UploadBufferSubData(benchmark::State& ioState) {
  Bed bed(uint32_t(ioState.range(0)), 1);
  if (!bed.ok) return ioState.SkipWithError("no EGL context");
  TaskPool pool(2);
  const uint32_t n = bed.world->particles().size();
  std::vector<std::byte> staging(std::size_t(n) * sizeof(SphereInstance));
  GLuint buffer = 0;
  glCreateBuffers(1, &buffer);
  glNamedBufferStorage(buffer, GLsizeiptr(staging.size()), nullptr, GL_DYNAMIC_STORAGE_BIT);
  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  SphereRenderer::writeInstances(pool, bed.world->particles(), ColourBy::Speed, staging);  // warm-up
  glNamedBufferSubData(buffer, 0, GLsizeiptr(staging.size()), staging.data());
  glFinish();
  for (auto _ : ioState) {
    SphereRenderer::writeInstances(pool, bed.world->particles(), ColourBy::Speed, staging);
    glNamedBufferSubData(buffer, 0, GLsizeiptr(staging.size()), staging.data());
    // Consume the buffer like the ring benchmark does (one point from it).
    glVertexArrayVertexBuffer(vao, 0, buffer, 0, 16);
    glBindVertexArray(vao);
    glDrawArrays(GL_POINTS, 0, 1);
  }
  glFinish();
  glDeleteVertexArrays(1, &vao);
  glDeleteBuffers(1, &buffer);
  ioState.counters["particles"] = n;
}

void BM_Frame(benchmark::State& ioState) {
  const bool impostor = ioState.range(1) == 0;
  Bed bed(uint32_t(ioState.range(0)), 1);
  if (!bed.ok) return ioState.SkipWithError("no EGL context");
  ViewOptions view;
  view.mode = impostor ? SphereMode::Impostor : SphereMode::Icosphere;
  const OrbitCamera cam = bed.renderer->defaultCamera();
  const float radius = 0.5f * bed.world->scene().fluid.spacing;
  for (auto _ : ioState) {
    bed.renderer->render(*bed.ctx, cam, bed.world->particles(), radius, view, "");
    glFinish();
  }
  ioState.counters["particles"] = bed.world->particles().size();
  ioState.SetLabel(impostor ? "impostor" : "icosphere L1");
}

void BM_TeaFrame(benchmark::State& ioState) {
  Bed bed(uint32_t(ioState.range(0)), 1);
  if (!bed.ok) return ioState.SkipWithError("no EGL context");
  ViewOptions view;
  view.look = Look::Tea;
  view.quality = qualityPreset(ioState.range(1) == 0 ? "realtime" : "offline").value();
  const OrbitCamera cam = bed.renderer->defaultCamera();
  const float radius = 0.5f * bed.world->scene().fluid.spacing;
  bed.renderer->render(*bed.ctx, cam, bed.world->particles(), radius, view, "");  // creates the targets
  bed.renderer->realistic()->setProfiling(true);
  PassTimes sum;
  int frames = 0;
  for (auto _ : ioState) {
    bed.renderer->render(*bed.ctx, cam, bed.world->particles(), radius, view, "");
    glFinish();
    const PassTimes& t = bed.renderer->realistic()->times();
    sum.shadow += t.shadow, sum.caustics += t.caustics, sum.scene += t.scene, sum.fluidDepth += t.fluidDepth, sum.thickness += t.thickness;
    sum.smooth += t.smooth, sum.composite += t.composite, sum.steam += t.steam, sum.tonemap += t.tonemap;
    ++frames;
  }
  const double n = std::max(frames, 1);
  ioState.counters["shadow_ms"] = sum.shadow / n;
  ioState.counters["caustics_ms"] = sum.caustics / n;
  ioState.counters["scene_ms"] = sum.scene / n;
  ioState.counters["depth_ms"] = sum.fluidDepth / n;
  ioState.counters["thickness_ms"] = sum.thickness / n;
  ioState.counters["smooth_ms"] = sum.smooth / n;
  ioState.counters["composite_ms"] = sum.composite / n;
  ioState.counters["steam_ms"] = sum.steam / n;
  ioState.counters["tonemap_ms"] = sum.tonemap / n;
  ioState.counters["particles"] = bed.world->particles().size();
  ioState.SetLabel(view.quality.name);
}

void BM_PourFrame(benchmark::State& ioState) {
  auto c = Context::createHeadless(1280, 720, false);
  if (!c) return ioState.SkipWithError("no EGL context");
  auto scene = loadScene(std::string(SPH_SCENES_DIR) + "/pour.json");
  if (!scene) return ioState.SkipWithError(scene.message().c_str());
  auto w = World::create(scene.value(), 2);
  if (!w) return ioState.SkipWithError(w.message().c_str());
  World& world = *w.value();
  world.advanceTo(4.0);
  auto r = SceneRenderer::create(world);
  if (!r) return ioState.SkipWithError(r.message().c_str());
  SceneRenderer& renderer = *r.value();
  renderer.updatePoses(world.primitives());
  const bool steam = ioState.range(1) != 0;
  renderer.setAir(steam ? world.airField() : nullptr);
  ViewOptions view;
  view.look = Look::Tea;
  view.quality = qualityPreset(ioState.range(0) == 0 ? "realtime" : "offline").value();
  const OrbitCamera cam = renderer.defaultCamera();
  const float radius = 0.5f * scene.value().fluid.spacing;
  renderer.render(*c.value(), cam, world.particles(), radius, view, "");
  renderer.realistic()->setProfiling(true);
  double steamMs = 0.0;
  int frames = 0;
  for (auto _ : ioState) {
    renderer.render(*c.value(), cam, world.particles(), radius, view, "");
    glFinish();
    steamMs += renderer.realistic()->times().steam;
    ++frames;
  }
  ioState.counters["steam_ms"] = steamMs / std::max(frames, 1);
  ioState.counters["particles"] = world.particles().size();
  ioState.SetLabel(view.quality.name + (steam ? ", steam" : ", no steam"));
}

void minStat(benchmark::internal::Benchmark* ioB) {
  ioB->Unit(benchmark::kMillisecond)->UseRealTime();
  ioB->ComputeStatistics("min", [](const std::vector<double>& inV) { return *std::min_element(inV.begin(), inV.end()); });
}

BENCHMARK(BM_UploadRing)->Arg(100000)->Arg(1000000)->ArgName("N")->Apply(minStat);
BENCHMARK(BM_UploadBufferSubData)->Arg(100000)->Arg(1000000)->ArgName("N")->Apply(minStat);
BENCHMARK(BM_TeaFrame)->ArgsProduct({{10000, 100000}, {0, 1}})->ArgNames({"N", "offline"})->Apply(minStat);
BENCHMARK(BM_PourFrame)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"offline", "steam"})->Iterations(3)->Apply(minStat);
BENCHMARK(BM_Frame)->ArgsProduct({{10000, 100000, 1000000}, {0, 1}})->ArgNames({"N", "icosphere"})->Apply(minStat);

}  // namespace
}  // namespace sph::gl
