// teapour_render: a scene rendered offscreen (EGL, no display needed) to numbered PNG frames at a chosen
// resolution and frame rate, and to an MP4 when ffmpeg is installed. `teapour_render --help` lists the
// flags (CLI11, tools/cli_options.h).
#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "capture/frame_capture.h"
#include "load_scene.h"
#include "io/frame_writer.h"
#include "io/input_log.h"
#include "io/scene_loader.h"
#include "particles/particle_store.h"
#include "scene/scene_renderer.h"

namespace {

struct Options {
  sph::cli::CommonOptions common;
  std::string out;
  int width = 1280, height = 720;
  double fps = -1;
  bool noMp4 = false, noText = false;
  std::vector<std::string> meshes;
  std::string replay;
  sph::InputLog inputs;
  int look = 1, quality = 0, mode = 0, colour = 0;  // indices into the choices below
};

int fail(const std::string& inMsg, int inStatus = sph::cli::kBadInput) {
  std::fprintf(stderr, "teapour_render: %s\n", inMsg.c_str());
  return inStatus;
}

void addOptions(CLI::App& ioApp, Options& ioO) {
  sph::cli::addScene(ioApp, ioO.common);
  ioApp.add_option("--out", ioO.out, "frame folder (default out/<scene name>_frames)");
  ioApp.add_option("--width", ioO.width, "image width in pixels")->check(CLI::Range(16, 8192));
  ioApp.add_option("--height", ioO.height, "image height in pixels")->check(CLI::Range(16, 8192));
  ioApp.add_option("--fps", ioO.fps, "frames per simulated second (default the scene's)")->check(CLI::Range(0.1, 1000.0));
  sph::cli::addDuration(ioApp, ioO.common);
  sph::cli::addThreads(ioApp, ioO.common);
  sph::cli::addChoice(ioApp, "--look", ioO.look, {"spheres", "tea"},
                      "tea (the realistic look, default) or spheres (the debugging view)");
  sph::cli::addChoice(ioApp, "--quality", ioO.quality, {"offline", "realtime"},
                      "the tea look's preset: offline (2x2 supersampling, 6 filter iterations, default) or realtime");
  sph::cli::addChoice(ioApp, "--mode", ioO.mode, {"impostor", "icosphere"}, "how the spheres view draws particles");
  sph::cli::addChoice(ioApp, "--colour,--color", ioO.colour, {"speed", "density", "pressure", "temperature"},
                        "the spheres view's colouring (temperature: with the heat effect)");
  ioApp.add_flag("--no-mp4", ioO.noMp4, "PNG frames only");
  ioApp.add_flag("--no-text", ioO.noText, "leave out the time and particle count in the corner");
  ioApp.add_option("--mesh", ioO.meshes, "draw an STL model (binary or ASCII) in the scene; repeatable");
  ioApp.add_option("--replay", ioO.replay,
                   "an input log (teapour_view --record): the hand's events at their frames, to the recording's end")
      ->check(CLI::ExistingFile);
}

sph::gl::ViewOptions viewOf(const Options& inO) {
  sph::gl::ViewOptions view;
  view.look = static_cast<sph::gl::Look>(inO.look);
  view.quality = sph::gl::qualityPreset(inO.quality == 0 ? "offline" : "realtime").value();
  view.mode = static_cast<sph::gl::SphereMode>(inO.mode);
  view.colour = static_cast<sph::gl::ColourBy>(inO.colour);
  return view;
}

/// Refuses, before the first frame, an image size the GL or the memory cannot give. The tea look renders
/// at supersample x the output size into 90 bytes of targets per rendered pixel: the 4x multisampled scene
/// (RGBA16F + depth32, 48), its resolve (12), the composite (8), and the fluid's depth (8), thickness (6)
/// and two smoothing buffers (8). llvmpipe holds them in main memory.
sph::Result<bool> checkTargetSize(const Options& inO, const sph::gl::ViewOptions& inView) {
  GLint maxTexture = 0, maxRenderbuffer = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxRenderbuffer);
  const int ss = inView.look == sph::gl::Look::Tea ? inView.quality.supersample : 1;
  const int limit = std::min(maxTexture, maxRenderbuffer);
  const std::string size = std::to_string(inO.width) + "x" + std::to_string(inO.height);
  if (inO.width * ss > limit || inO.height * ss > limit)
    return sph::Errors{"--width/--height: " + size + " at " + std::to_string(ss) + "x" + std::to_string(ss) +
                       " supersampling needs " + std::to_string(inO.width * ss) + "x" + std::to_string(inO.height * ss) +
                       " targets; this GL's limit is " + std::to_string(limit) + "; lower the size or use --quality realtime"};
  const double bytes = 90.0 * double(inO.width) * inO.height * ss * ss;
  const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > 0.5 * memory)
    return sph::Errors{"--width/--height: " + size + " at " + std::to_string(ss) + "x" + std::to_string(ss) +
                       " supersampling needs about " + std::to_string(int(bytes / 1073741824.0)) +
                       " GiB of render targets, more than half of this machine's " +
                       std::to_string(int(memory / 1073741824.0)) + " GiB; lower the size or use --quality realtime"};
  return true;
}

/// Renders every frame of the world's scene; returns the exit status.
int renderFrames(sph::World& ioWorld, const Options& inO, const sph::gl::ViewOptions& inView) {
  const int width = inO.width, height = inO.height;
  const bool mp4 = !inO.noMp4, overlay = !inO.noText;
  std::string outDir = inO.out;
  const sph::gl::ViewOptions& view = inView;
  auto ctx = sph::gl::Context::createHeadless(width, height, false);
  if (!ctx) {
    std::fputs(ctx.message().c_str(), stderr);
    return 1;
  }
  if (auto fits = checkTargetSize(inO, view); !fits) return fail(fits.message());
  auto renderer = sph::gl::SceneRenderer::create(ioWorld);
  if (!renderer) {
    std::fputs(renderer.message().c_str(), stderr);
    return 1;
  }
  for (const std::string& m : inO.meshes)
    if (auto added = renderer.value()->addStl(m); !added) return fail(added.message());
  const sph::SceneDesc& s = ioWorld.scene();
  if (outDir.empty()) outDir = "out/" + s.name + "_frames";
  const std::string mp4Path = mp4 && sph::gl::haveFfmpeg() ? outDir + "/" + s.name + ".mp4" : "";
  sph::gl::FrameCapture capture;
  auto prepared = sph::prepareOutputFolder(outDir, {"frame_", s.name}, {".png", ".png.tmp", ".mp4"});
  if (!prepared) return fail(prepared.message(), sph::cli::kOutputFailure);
  if (prepared.value() > 0) std::printf("%s: removed %d files of an earlier run\n", outDir.c_str(), prepared.value());
  if (auto ok = capture.open(outDir, width, height, s.frameRate, mp4Path); !ok) return fail(ok.message(), sph::cli::kOutputFailure);
  std::printf("%s: %u particles, %dx%d, %s\n", s.name.c_str(), ioWorld.particles().size(), width, height,
              ctx.value()->description().c_str());
  // A replay ends where its recording did, in double (a float duration would shift the last frame).
  const bool toEnd = !inO.replay.empty() && inO.inputs.end >= 0.0 && inO.common.duration <= 0;
  const sph::FrameTimes times{toEnd ? inO.inputs.end : double(s.duration), s.frameRate};
  const int frames = times.count();
  const sph::gl::OrbitCamera camera = renderer.value()->defaultCamera();
  const auto start = std::chrono::steady_clock::now();
  double renderMs = 0;
  std::size_t nextInput = 0;
  for (int f = 0; f <= frames; ++f) {
    if (f > 0) {
      // A replay's events act at the frame boundary the viewer applied them at, before the frame.
      if (auto ok = sph::applyInputs(ioWorld, inO.inputs, nextInput); !ok) return fail(ok.message());
      ioWorld.advanceTo(times.time(f));
    }
    renderer.value()->updatePoses(ioWorld.primitives());
    const auto r0 = std::chrono::steady_clock::now();
    char text[128];
    std::snprintf(text, sizeof text, "t = %.2f s   %u particles", ioWorld.time(), ioWorld.particles().size());
    renderer.value()->render(*ctx.value(), camera, ioWorld.particles(), 0.5f * s.fluid.spacing, view,
                             overlay ? text : "");
    const sph::gl::Image img = sph::gl::readFramebuffer(ctx.value()->framebuffer(), width, height);
    renderMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    if (auto ok = capture.write(img, f); !ok) return fail(ok.message(), sph::cli::kOutputFailure);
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
  if (!inO.replay.empty())
    std::printf("replayed %s: t = %.4f s, %u particles, final state hash %016llx\n", inO.replay.c_str(), ioWorld.time(),
                ioWorld.particles().size(), static_cast<unsigned long long>(ioWorld.stateHash()));
  return errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc's heap trimming makes Mesa's llvmpipe several times slower on large draws; keep freed memory.
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"teapour_render: renders a scene headless (EGL) to DIR/frame_NNNNN.png and DIR/<name>.mp4 when\n"
               "ffmpeg is on the PATH. exit status: 0 done, 1 GL trouble, 2 bad input (nothing run), 3 a file\n"
               "could not be written",
               "teapour_render"};
  Options o;
  addOptions(app, o);
  if (const int status = sph::cli::parse(app, argc, argv); status >= 0) return status;
  std::optional<sph::SceneDesc> scene = sph::cli::loadSceneOrReport(o.common);
  if (!scene) return sph::cli::kBadInput;
  if (!o.replay.empty()) {
    // The viewer stepped the scene's own frames; another rate would land on other times.
    if (o.fps > 0) return fail("--fps: a replay runs at the scene's frame rate, as it was recorded; leave --fps out");
    auto log = sph::readInputLog(o.replay);
    if (!log) return fail(log.message().substr(0, log.message().size() - 1));
    o.inputs = std::move(log.value());
  }
  if (o.fps > 0) scene.value().frameRate = float(o.fps);
  auto world = sph::World::create(scene.value(), o.common.threads);
  if (!world) {
    std::fputs(world.message().c_str(), stderr);
    return sph::cli::kBadInput;
  }
  return renderFrames(*world.value(), o, viewOf(o));
}
