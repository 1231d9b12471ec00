// teapour_render: a scene rendered offscreen (EGL, no display needed) to numbered PNG frames at a chosen
// resolution and frame rate, and to an MP4 when ffmpeg is installed.
//
//   teapour_render <scene.json> [--out DIR] [--width W] [--height H] [--fps F] [--duration S]
//                  [--look tea|spheres] [--quality offline|realtime] [--mode impostor|icosphere]
//                  [--colour speed|density|pressure] [--threads N] [--no-mp4] [--no-text] [--mesh FILE.stl ...]
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "capture/frame_capture.h"
#include "io/scene_loader.h"
#include "scene/scene_renderer.h"

namespace {

constexpr const char* kUsage =
    "usage: teapour_render <scene.json> [--out DIR] [--width W] [--height H] [--fps F] [--duration S]\n"
    "                      [--look tea|spheres] [--quality offline|realtime] [--mode impostor|icosphere]\n"
    "                      [--colour speed|density|pressure] [--threads N] [--no-mp4] [--no-text]\n"
    "                      [--mesh FILE.stl ...]\n"
    "Renders the scene headless (EGL) to DIR/frame_NNNNN.png (default out/<name>_frames) and DIR/<name>.mp4\n"
    "when ffmpeg is on the PATH. Defaults: 1280x720, the scene's frame rate, the realistic tea look at the\n"
    "offline preset (2x2 supersampling, 6 filter iterations, 2048 shadow map). --look spheres is the\n"
    "debugging view: impostors (or icospheres) coloured by speed, density or pressure. --no-text leaves\n"
    "out the time and particle count in the corner.\n"
    "--mesh draws an STL model (binary or ASCII) in the scene, with smooth normals where vertices weld.\n";

int fail(const std::string& inMsg) {
  std::fprintf(stderr, "teapour_render: %s\n", inMsg.c_str());
  return 2;
}

bool number(const char* inS, double inLo, double inHi, double& outV) {
  char* end = nullptr;
  outV = std::strtod(inS, &end);
  return end != inS && *end == '\0' && std::isfinite(outV) && outV >= inLo && outV <= inHi;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc's heap trimming makes Mesa's llvmpipe several times slower on large draws; keep freed memory.
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  std::string outDir;
  int width = 1280, height = 720, threads = 0;
  double fps = -1, duration = -1;
  bool mp4 = true, overlay = true;
  std::vector<std::string> meshes;
  sph::gl::ViewOptions view;
  view.look = sph::gl::Look::Tea;
  view.quality = sph::gl::qualityPreset("offline").value();
  for (int a = 2; a < argc; ++a) {
    const std::string arg = argv[a];
    const char* v = a + 1 < argc ? argv[a + 1] : nullptr;
    double x = 0;
    auto need = [&](const char* inWhat) { return fail(arg + " needs " + inWhat + (v ? std::string(", found '") + v + "'" : "")); };
    if (arg == "--out") {
      if (!v) return need("a folder");
      outDir = v, ++a;
    } else if (arg == "--width" || arg == "--height") {
      if (!v || !number(v, 16, 8192, x) || x != std::floor(x)) return need("an integer from 16 to 8192");
      (arg == "--width" ? width : height) = int(x), ++a;
    } else if (arg == "--fps") {
      if (!v || !number(v, 0.1, 1000, x)) return need("frames per second in [0.1, 1000]");
      fps = x, ++a;
    } else if (arg == "--duration") {
      if (!v || !number(v, 1e-3, 1e5, x)) return need("seconds in [0.001, 1e5]");
      duration = x, ++a;
    } else if (arg == "--threads") {
      if (!v || !number(v, 0, 1024, x) || x != std::floor(x)) return need("an integer from 0 to 1024");
      threads = int(x), ++a;
    } else if (arg == "--look") {
      if (v && !std::strcmp(v, "tea")) view.look = sph::gl::Look::Tea;
      else if (v && !std::strcmp(v, "spheres")) view.look = sph::gl::Look::Spheres;
      else return need("tea or spheres");
      ++a;
    } else if (arg == "--quality") {
      auto q = sph::gl::qualityPreset(v ? v : "");
      if (!v || !q) return need("offline or realtime");
      view.quality = q.value(), ++a;
    } else if (arg == "--mode") {
      if (v && !std::strcmp(v, "impostor")) view.mode = sph::gl::SphereMode::Impostor;
      else if (v && !std::strcmp(v, "icosphere")) view.mode = sph::gl::SphereMode::Icosphere;
      else return need("impostor or icosphere");
      ++a;
    } else if (arg == "--colour" || arg == "--color") {
      if (v && !std::strcmp(v, "speed")) view.colour = sph::gl::ColourBy::Speed;
      else if (v && !std::strcmp(v, "density")) view.colour = sph::gl::ColourBy::Density;
      else if (v && !std::strcmp(v, "pressure")) view.colour = sph::gl::ColourBy::Pressure;
      else return need("speed, density or pressure");
      ++a;
    } else if (arg == "--no-text") {
      overlay = false;
    } else if (arg == "--no-mp4") {
      mp4 = false;
    } else if (arg == "--mesh") {
      if (!v) return need("an STL file");
      meshes.push_back(v), ++a;
    } else {
      return fail("unknown option '" + arg + "' (see teapour_render --help)");
    }
  }
  auto scene = sph::loadScene(argv[1]);
  if (!scene) {
    std::fputs(scene.message().c_str(), stderr);
    return 2;
  }
  if (duration > 0) scene.value().duration = float(duration);
  if (fps > 0) scene.value().frameRate = float(fps);
  auto world = sph::World::create(scene.value(), threads);
  if (!world) {
    std::fputs(world.message().c_str(), stderr);
    return 2;
  }
  auto ctx = sph::gl::Context::createHeadless(width, height, false);
  if (!ctx) {
    std::fputs(ctx.message().c_str(), stderr);
    return 1;
  }
  auto renderer = sph::gl::SceneRenderer::create(*world.value());
  if (!renderer) {
    std::fputs(renderer.message().c_str(), stderr);
    return 1;
  }
  for (const std::string& m : meshes)
    if (auto added = renderer.value()->addStl(m); !added) return fail(added.message());
  const sph::SceneDesc& s = world.value()->scene();
  if (outDir.empty()) outDir = "out/" + s.name + "_frames";
  const std::string mp4Path = mp4 && sph::gl::haveFfmpeg() ? outDir + "/" + s.name + ".mp4" : "";
  sph::gl::FrameCapture capture;
  if (auto ok = capture.open(outDir, width, height, s.frameRate, mp4Path); !ok) return fail(ok.message());
  std::printf("%s: %u particles, %dx%d, %s\n", s.name.c_str(), world.value()->particles().size(), width, height,
              ctx.value()->description().c_str());
  const int frames = std::max(1, int(std::lround(s.duration * s.frameRate)));
  const sph::gl::OrbitCamera camera = renderer.value()->defaultCamera();
  const auto start = std::chrono::steady_clock::now();
  double renderMs = 0;
  for (int f = 0; f <= frames; ++f) {
    if (f > 0) world.value()->advanceTo(double(f) / s.frameRate);
    renderer.value()->updatePoses(world.value()->primitives());
    const auto r0 = std::chrono::steady_clock::now();
    char text[128];
    std::snprintf(text, sizeof text, "t = %.2f s   %u particles", world.value()->time(), world.value()->particles().size());
    renderer.value()->render(*ctx.value(), camera, world.value()->particles(), 0.5f * s.fluid.spacing, view,
                             overlay ? text : "");
    const sph::gl::Image img = sph::gl::readFramebuffer(ctx.value()->framebuffer(), width, height);
    renderMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    if (auto ok = capture.write(img, f); !ok) return fail(ok.message());
    std::fprintf(stderr, "\rframe %d/%d", f, frames);
  }
  std::fputc('\n', stderr);
  const std::string closed = capture.close();
  if (!closed.empty()) std::fprintf(stderr, "teapour_render: %s\n", closed.c_str());
  const int errors = ctx.value()->errorCount();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d frames in %.1f s (render + readback %.1f ms per frame), GL errors: %d\n", frames + 1, wall,
              renderMs / (frames + 1), errors);
  const std::string mp4Note = !mp4 ? " (MP4 off: --no-mp4)" : mp4Path.empty() ? " (ffmpeg not found: no MP4)" : " and " + mp4Path;
  std::printf("output: %s/frame_*.png%s\n", outDir.c_str(), mp4Note.c_str());
  return errors == 0 ? 0 : 1;
}
