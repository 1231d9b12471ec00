// teapour: the headless command-line runner.
//
//   teapour run <scene.json> [--out DIR] [--threads N] [--duration S] [--no-ply] [--quiet]
//   teapour check <scene.json>        validate a scene without running it
//   teapour --help
//
// A run writes DIR/frame_00000.ply ... (binary little-endian PLY: position, velocity, density, pressure,
// id) and DIR/stats.csv (one row per frame, plus the scene's probes), shows a progress bar with ETA on
// stderr, and prints the milliseconds per step of every stage at the end (StageTimes::kStages). A run
// simulates exactly the scene's duration (its last frame may be shorter) and first removes the frames and
// stats.csv that an earlier run left in DIR. Exit status: 0 done, 1 non-finite state, 2 bad input, 3 a
// file could not be written.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "load_scene.h"
#include "teapour_cli.h"
#include "io/frame_writer.h"
#include "io/scene_loader.h"
#include "particles/particle_store.h"
#include "core/parallel.h"
#include "probes/probes.h"
#include "simd/wide.h"
#include "sph/world.h"

namespace {

using sph::cli::RunOptions;

int fail(const std::string& inMsg, int inStatus = sph::cli::kBadInput) {
  std::fprintf(stderr, "teapour: %s\n", inMsg.c_str());
  return inStatus;
}

void progress(double inFraction, double inElapsed, double inSimTime) {
  const int width = 30;
  const int filled = static_cast<int>(inFraction * width);
  const double eta = inFraction > 1e-6 ? inElapsed * (1.0 - inFraction) / inFraction : 0.0;
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t=%.3fs  elapsed %.1fs  ETA %.1fs ", filled,
               "##############################", width - filled, "", 100.0 * inFraction, inSimTime, inElapsed, eta);
  std::fflush(stderr);
}

void printSummary(const sph::World& inWorld, double inWall) {
  const sph::StageTimes& t = inWorld.stageTimes();
  const double perStep = t.steps ? 1.0 / double(t.steps) : 0.0;
  std::printf("simulated %.3f s in %.2f s wall (%.3f sim-s per wall-s), %llu steps, mean dt %.3g s\n", inWorld.time(),
              inWall, inWorld.time() / inWall, static_cast<unsigned long long>(t.steps), inWorld.time() * perStep);
  // Every stage the scene's solver ran, in step order (a WCSPH step has no solves, a DFSPH step no EOS).
  std::printf("ms per step:");
  for (const sph::StageTimes::Stage& s : sph::StageTimes::kStages)
    if (t.*s.field > 0.0) std::printf("  %s %.3f", s.name, t.*s.field * perStep);
  std::printf("  total %.3f\n", t.total * perStep);
}

/// Steps the world frame by frame, writing each frame; returns the exit status.
int runFrames(sph::World& ioWorld, const RunOptions& inOptions, const std::string& inOutDir) {
  const sph::SceneDesc& s = ioWorld.scene();
  sph::StatsCsv csv;
  if (s.output.csv) {
    if (auto opened = csv.open(inOutDir + "/stats.csv", s.probes); !opened)
      return fail(opened.message(), sph::cli::kOutputFailure);
  }
  const sph::FrameTimes times{s.duration, s.frameRate};
  const int frames = times.count();
  const auto start = std::chrono::steady_clock::now();
  uint32_t flags = 0, nonFinite = 0;
  uint64_t capped = 0;
  auto writeFrame = [&](int inFrame) -> sph::Result<bool> {
    if (s.output.csv)
      if (auto w = csv.write(ioWorld.stats(), sph::measureProbes(s, ioWorld.particles())); !w) return w;
    if (inOptions.noPly || !s.output.ply || inFrame % s.output.every != 0) return true;
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%05d.ply", inFrame);
    return sph::writePly(inOutDir + name, ioWorld.particles());
  };
  if (auto w = writeFrame(0); !w) return fail(w.message(), sph::cli::kOutputFailure);
  for (int frame = 1; frame <= frames; ++frame) {
    const sph::StepStatus st = ioWorld.advanceTo(times.time(frame));
    flags |= st.flags;
    nonFinite += st.nonFinite;
    capped += (st.flags & sph::kDtCapped) ? 1 : 0;
    if (auto w = writeFrame(frame); !w) return fail(w.message(), sph::cli::kOutputFailure);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!inOptions.quiet) progress(double(frame) / frames, elapsed, ioWorld.time());
  }
  if (!inOptions.quiet) std::fputc('\n', stderr);
  printSummary(ioWorld, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (flags & sph::kDtCapped)
    std::printf("note: max_time_step %.3g s exceeded the stable step in %llu of %d frames and was capped\n",
                s.solver.maxTimeStep, static_cast<unsigned long long>(capped), frames);
  if (flags & sph::kDtBelowMinimum)
    std::printf("warning: stability needed steps below min_time_step %.3g s; lower it or coarsen the scene\n",
                s.solver.minTimeStep);
  std::printf("output: %s/\n", inOutDir.c_str());
  if (flags & sph::kNonFinite) {
    std::fprintf(stderr, "teapour: %u particles had non-finite state; the scene is unstable (lower cfl)\n", nonFinite);
    return sph::cli::kNonFinite;
  }
  return sph::cli::kSuccess;
}

/// Loads and creates the scene's world; returns null after printing the errors.
std::unique_ptr<sph::World> load(const sph::cli::CommonOptions& inOptions) {
  std::optional<sph::SceneDesc> scene = sph::cli::loadSceneOrReport(inOptions);
  if (!scene) return nullptr;
  auto created = sph::World::create(scene.value(), inOptions.threads);
  if (!created) {
    std::fputs(created.message().c_str(), stderr);
    return nullptr;
  }
  const sph::World& w = *created.value();
  const sph::SceneDesc& s = w.scene();
  std::printf("%s: %u particles, h = %.4g m, c_s = %.3g m/s, %s, %d threads, SIMD %s\n", s.name.c_str(),
              w.particles().size(), w.supportRadius(), w.speedOfSound(),
              s.fluid.kernel == sph::KernelType::CubicSpline ? "cubic spline" : "Wendland C2", w.pool().threadCount(),
              sph::simd::isaName());
  return std::move(created.value());
}

}  // namespace

int main(int argc, char** argv) {
  const auto cl = sph::cli::makeTeapourCommandLine();
  if (const int status = sph::cli::parse(cl->app, argc, argv); status >= 0) return status;
  if (cl->check->parsed()) {
    if (!load(cl->checkOptions)) return sph::cli::kBadInput;
    std::printf("%s: OK\n", cl->checkOptions.scene.c_str());
    return sph::cli::kSuccess;
  }
  const RunOptions& run = cl->runOptions;
  std::unique_ptr<sph::World> world = load(run.common);
  if (!world) return sph::cli::kBadInput;
  const std::string outDir = run.out.empty() ? "out/" + world->scene().name : run.out;
  auto prepared = sph::prepareOutputFolder(outDir, {"frame_", "stats"}, {".ply", ".ply.tmp", ".csv"});
  if (!prepared) return fail(prepared.message(), sph::cli::kOutputFailure);
  if (prepared.value() > 0) std::printf("%s: removed %d files of an earlier run\n", outDir.c_str(), prepared.value());
  return runFrames(*world, run, outDir);
}
