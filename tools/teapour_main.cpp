// teapour: the headless command-line runner.
//
//   teapour run <scene.json> [--out DIR] [--threads N] [--duration S] [--no-ply] [--quiet]
//   teapour check <scene.json>        validate a scene without running it
//   teapour --help
//
// A run writes DIR/frame_00000.ply ... (binary little-endian PLY: position, velocity, density, pressure,
// id) and DIR/stats.csv (one row per frame), shows a progress bar with ETA on stderr, and prints the
// per-stage timings at the end. Exit status: 0 done, 1 runtime trouble (non-finite state), 2 bad input.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "io/frame_writer.h"
#include "io/scene_loader.h"
#include "simd/wide.h"
#include "sph/world.h"

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  teapour run <scene.json> [--out DIR] [--threads N] [--duration S] [--no-ply] [--quiet]\n"
    "  teapour check <scene.json>\n"
    "  teapour --help\n"
    "\n"
    "run     simulate the scene headless; writes DIR/frame_NNNNN.ply and DIR/stats.csv\n"
    "        (DIR defaults to out/<scene name>)\n"
    "check   load and validate the scene, print every problem, run nothing\n"
    "\n"
    "options:\n"
    "  --out DIR       output folder (created if missing)\n"
    "  --threads N     worker threads, 0 = all hardware threads (default 0)\n"
    "  --duration S    simulated seconds, overriding the scene's duration\n"
    "  --no-ply        write only stats.csv\n"
    "  --quiet         no progress bar\n"
    "\n"
    "exit status: 0 success, 1 the simulation reported non-finite values, 2 bad input\n";

int fail(const std::string& inMsg) {
  std::fprintf(stderr, "teapour: %s\n", inMsg.c_str());
  return 2;
}

bool parseNumber(const char* inText, double& outV) {
  char* end = nullptr;
  outV = std::strtod(inText, &end);
  return end != inText && *end == '\0' && std::isfinite(outV);
}

void progress(double inFraction, double inElapsed, double inSimTime) {
  const int width = 30;
  const int filled = static_cast<int>(inFraction * width);
  const double eta = inFraction > 1e-6 ? inElapsed * (1.0 - inFraction) / inFraction : 0.0;
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t=%.3fs  elapsed %.1fs  ETA %.1fs ", filled,
               "##############################", width - filled, "", 100.0 * inFraction, inSimTime, inElapsed, eta);
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command != "run" && command != "check")
    return fail("unknown command '" + command + "'; valid commands: run, check (see teapour --help)");
  if (argc < 3) return fail(command + ": missing <scene.json> (see teapour --help)");
  const std::string scenePath = argv[2];
  std::string outDir;
  int threads = 0;
  double duration = -1.0;
  bool ply = true, quiet = false;
  for (int a = 3; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&](const char* inName) -> const char* {
      if (a + 1 >= argc) return nullptr;
      (void)inName;
      return argv[++a];
    };
    double v = 0;
    if (arg == "--out") {
      const char* s = value("--out");
      if (!s) return fail("--out needs a folder");
      outDir = s;
    } else if (arg == "--threads") {
      const char* s = value("--threads");
      if (!s || !parseNumber(s, v) || v < 0 || v > 1024 || v != std::floor(v))
        return fail("--threads needs an integer from 0 to 1024, found '" + std::string(s ? s : "") + "'");
      threads = static_cast<int>(v);
    } else if (arg == "--duration") {
      const char* s = value("--duration");
      if (!s || !parseNumber(s, v) || v <= 0 || v > 1e5)
        return fail("--duration needs seconds in (0, 1e5], found '" + std::string(s ? s : "") + "'");
      duration = v;
    } else if (arg == "--no-ply") {
      ply = false;
    } else if (arg == "--quiet") {
      quiet = true;
    } else {
      return fail("unknown option '" + arg + "' (valid: --out, --threads, --duration, --no-ply, --quiet)");
    }
  }

  auto scene = sph::loadScene(scenePath);
  if (!scene) {
    std::fputs(scene.message().c_str(), stderr);
    return 2;
  }
  if (duration > 0) scene.value().duration = static_cast<float>(duration);
  auto created = sph::World::create(scene.value(), threads);
  if (!created) {
    std::fputs(created.message().c_str(), stderr);
    return 2;
  }
  sph::World& world = *created.value();
  const sph::SceneDesc& s = world.scene();
  std::printf("%s: %u particles, h = %.4g m, c_s = %.3g m/s, %s, %d threads, SIMD %s\n", s.name.c_str(),
              world.particles().size(), world.supportRadius(), world.speedOfSound(),
              s.fluid.kernel == sph::KernelType::CubicSpline ? "cubic spline" : "Wendland C2",
              world.pool().threadCount(), sph::simd::isaName());
  if (command == "check") {
    std::printf("%s: OK\n", scenePath.c_str());
    return 0;
  }

  if (outDir.empty()) outDir = "out/" + s.name;
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) return fail(outDir + ": cannot create the output folder (" + ec.message() + ")");
  sph::StatsCsv csv;
  if (s.output.csv) {
    auto opened = csv.open(outDir + "/stats.csv");
    if (!opened) return fail(opened.message());
  }

  const int frames = std::max(1, static_cast<int>(std::lround(s.duration * s.frameRate)));
  const auto start = std::chrono::steady_clock::now();
  uint32_t flags = 0, nonFinite = 0;
  uint64_t capped = 0;
  auto writeFrame = [&](int inFrame) -> bool {
    if (s.output.csv) csv.write(world.stats());
    if (ply && s.output.ply && inFrame % s.output.every == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%05d.ply", inFrame);
      auto w = sph::writePly(outDir + name, world.particles());
      if (!w) {
        std::fputs(w.message().c_str(), stderr);
        return false;
      }
    }
    return true;
  };
  if (!writeFrame(0)) return 1;
  for (int frame = 1; frame <= frames; ++frame) {
    const sph::StepStatus st = world.advanceTo(double(frame) / s.frameRate);
    flags |= st.flags;
    nonFinite += st.nonFinite;
    capped += (st.flags & sph::kDtCapped) ? 1 : 0;
    if (!writeFrame(frame)) return 1;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!quiet) progress(double(frame) / frames, elapsed, world.time());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) std::fputc('\n', stderr);

  const sph::StageTimes& t = world.stageTimes();
  const double perStep = t.steps ? 1.0 / double(t.steps) : 0.0;
  std::printf("simulated %.3f s in %.2f s wall (%.3f sim-s per wall-s), %llu steps, mean dt %.3g s\n", world.time(),
              wall, world.time() / wall, static_cast<unsigned long long>(t.steps), world.time() * perStep);
  std::printf("ms per step: sort %.3f  density %.3f  divergence %.3f  pressure %.3f  forces %.3f  effects %.3f  "
              "integrate %.3f  collide %.3f  total %.3f\n",
              t.sort * perStep, t.density * perStep, t.divergence * perStep, t.pressure * perStep, t.forces * perStep,
              t.effects * perStep, t.integrate * perStep, t.collide * perStep, t.total * perStep);
  if (flags & sph::kDtCapped)
    std::printf("note: max_time_step %.3g s exceeded the stable step in %llu of %d frames and was capped\n",
                s.solver.maxTimeStep, static_cast<unsigned long long>(capped), frames);
  if (flags & sph::kDtBelowMinimum)
    std::printf("warning: stability needed steps below min_time_step %.3g s; lower it or coarsen the scene\n",
                s.solver.minTimeStep);
  std::printf("output: %s/\n", outDir.c_str());
  if (flags & sph::kNonFinite) {
    std::fprintf(stderr, "teapour: %u particles had non-finite state; the scene is unstable (lower cfl)\n", nonFinite);
    return 1;
  }
  return 0;
}
