// teapour_view: the real-time viewer. The simulation runs on its own thread (with its own TaskPool of
// workers), decoupled from drawing: the GL thread hands it a free ring region, the simulation writes its
// particles straight into it after a frame's steps, and the GL thread draws the newest filled region. A
// slow frame never stalls the solver and a slow step never stalls drawing.
//
//   mouse: left drag orbit, right drag (or shift + left) pan, wheel zoom
//   keys:  space pause/run, N single frame, R reset, T tea/spheres, Q realtime/offline quality,
//          M impostors/icospheres, C colour by speed/density/pressure, S screenshot (out/screenshots/), Esc quit
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>

#include "capture/frame_capture.h"
#include "io/scene_loader.h"
#include "scene/scene_renderer.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace {

using Clock = std::chrono::steady_clock;

/// What the two threads share, under one mutex.
struct Shared {
  std::mutex mutex;
  std::condition_variable wake;
  bool quit = false, paused = false, stepOnce = false, reset = false;
  sph::gl::ColourBy colour = sph::gl::ColourBy::Speed;
  // A region the GL thread handed over (index >= 0) and the one the simulation filled.
  sph::gl::MappedRing::Region offered, filled;
  sph::gl::MappedRing::Region returned;  // an offer too small for the particles now: the GL thread releases it
  uint32_t filledCount = 0;
  uint32_t liveCount = 0;  // the simulation's particle count now (emitters grow it): sizes the next offer
  glm::vec2 filledRange{0, 1};
  double simTime = 0, stepMs = 0, simPerWall = 0;
  std::vector<sph::Primitive> poses;  // the colliders as the simulation last left them (moving bodies)
};

void simulate(const sph::SceneDesc& inScene, int inThreads, Shared& ioShared) {
  auto created = sph::World::create(inScene, inThreads);
  std::unique_ptr<sph::World> world = std::move(created.value());
  const auto wallStart = Clock::now();
  double simStart = 0;
  while (true) {
    bool advance = false;
    {
      std::unique_lock lock(ioShared.mutex);
      ioShared.wake.wait_for(lock, std::chrono::milliseconds(ioShared.paused ? 50 : 0));
      if (ioShared.quit) return;
      if (ioShared.reset) {
        ioShared.reset = false;
        world = std::move(sph::World::create(inScene, inThreads).value());
        simStart = 0;
      }
      advance = !ioShared.paused || ioShared.stepOnce;
      ioShared.stepOnce = false;
    }
    if (advance) {
      world->resetStageTimes();
      world->advanceTo(world->time() + 1.0 / inScene.frameRate);
    }
    std::lock_guard lock(ioShared.mutex);
    ioShared.poses = world->primitives();
    ioShared.liveCount = world->particles().size();
    if (ioShared.offered.index >= 0 && ioShared.offered.bytes.size() >= world->particles().size() * 16) {
      ioShared.filledRange = sph::gl::SphereRenderer::writeInstances(world->pool(), world->particles(), ioShared.colour,
                                                                    ioShared.offered.bytes);
      ioShared.filled = ioShared.offered;
      ioShared.filledCount = world->particles().size();
      ioShared.offered = {};
    } else if (ioShared.offered.index >= 0) {
      ioShared.returned = ioShared.offered;
      ioShared.offered = {};
    }
    const sph::StageTimes& t = world->stageTimes();
    ioShared.simTime = world->time();
    if (t.steps > 0) ioShared.stepMs = t.total / double(t.steps);
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    ioShared.simPerWall = wall > 0 ? (world->time() - simStart) / wall : 0;
  }
}

struct Input {
  sph::gl::OrbitCamera* camera;
  Shared* shared;
  sph::gl::ViewOptions* view;
  bool screenshot = false;
  double lastX = 0, lastY = 0;
};

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs("usage: teapour_view <scene.json> [--threads N] [--look tea|spheres] [--quality realtime|offline]\n"
               "                   [--debug] [--quit-after SECONDS [--screenshot PNG]]\n"
               "mouse: left drag orbit, right drag or shift+left pan, wheel zoom\n"
               "keys: space pause, N single frame, R reset, T tea/spheres, Q quality, M sphere mode, C colouring,\n"
               "      S screenshot, Esc quit\n",
               argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  int threads = 0;
  bool debug = false;
  double quitAfter = -1;
  std::string finalShot;
  sph::gl::Look look = sph::gl::Look::Tea;
  sph::gl::Quality quality = sph::gl::qualityPreset("realtime").value();
  for (int a = 2; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--look") && a + 1 < argc) {
      const std::string v = argv[++a];
      if (v != "tea" && v != "spheres") {
        std::fprintf(stderr, "teapour_view: --look needs tea or spheres, found '%s'\n", v.c_str());
        return 2;
      }
      look = v == "tea" ? sph::gl::Look::Tea : sph::gl::Look::Spheres;
    } else if (!std::strcmp(argv[a], "--quality") && a + 1 < argc) {
      auto q = sph::gl::qualityPreset(argv[++a]);
      if (!q) {
        std::fprintf(stderr, "teapour_view: --quality: %s\n", q.message().c_str());
        return 2;
      }
      quality = q.value();
    } else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      threads = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--debug")) {
      debug = true;
    } else if (!std::strcmp(argv[a], "--quit-after") && a + 1 < argc) {
      quitAfter = std::atof(argv[++a]);  // wall seconds; for scripted runs and tests
    } else if (!std::strcmp(argv[a], "--screenshot") && a + 1 < argc) {
      finalShot = argv[++a];
    } else {
      std::fprintf(stderr,
                   "teapour_view: unknown option '%s' (valid: --threads N, --look tea|spheres, --quality realtime|offline,\n"
                   "  --debug, --quit-after S, --screenshot PNG)\n",
                   argv[a]);
      return 2;
    }
  }
  auto scene = sph::loadScene(argv[1]);
  if (!scene) {
    std::fputs(scene.message().c_str(), stderr);
    return 2;
  }
  auto probe = sph::World::create(scene.value(), 1);  // validates the scene once, for the camera and colliders
  if (!probe) {
    std::fputs(probe.message().c_str(), stderr);
    return 2;
  }
  auto ctx = sph::gl::Context::createWindow(1280, 720, ("teapour - " + scene.value().name).c_str(), debug);
  if (!ctx) {
    std::fputs(ctx.message().c_str(), stderr);
    return 1;
  }
  auto renderer = sph::gl::SceneRenderer::create(*probe.value());
  if (!renderer) {
    std::fputs(renderer.message().c_str(), stderr);
    return 1;
  }
  const uint32_t count = probe.value()->particles().size();
  probe.value().reset();

  Shared shared;
  sph::gl::OrbitCamera camera = renderer.value()->defaultCamera();
  sph::gl::ViewOptions view;
  view.look = look;
  view.quality = quality;
  Input input{&camera, &shared, &view};
  GLFWwindow* win = ctx.value()->window();
  glfwSetWindowUserPointer(win, &input);
  glfwSetScrollCallback(win, [](GLFWwindow* w, double, double dy) {
    static_cast<Input*>(glfwGetWindowUserPointer(w))->camera->zoom(float(dy));
  });
  glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    std::lock_guard lock(in.shared->mutex);
    switch (key) {
      case GLFW_KEY_SPACE: in.shared->paused = !in.shared->paused; break;
      case GLFW_KEY_N: in.shared->paused = true, in.shared->stepOnce = true; break;
      case GLFW_KEY_R: in.shared->reset = true; break;
      case GLFW_KEY_T:
        in.view->look = in.view->look == sph::gl::Look::Tea ? sph::gl::Look::Spheres : sph::gl::Look::Tea;
        break;
      case GLFW_KEY_Q:
        in.view->quality = sph::gl::qualityPreset(in.view->quality.name == "realtime" ? "offline" : "realtime").value();
        break;
      case GLFW_KEY_M:
        in.view->mode = in.view->mode == sph::gl::SphereMode::Impostor ? sph::gl::SphereMode::Icosphere
                                                                        : sph::gl::SphereMode::Impostor;
        break;
      case GLFW_KEY_C:
        in.shared->colour = static_cast<sph::gl::ColourBy>((int(in.shared->colour) + 1) % 3);
        in.view->colour = in.shared->colour;
        break;
      case GLFW_KEY_S: in.screenshot = true; break;
      case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
      default: break;
    }
    in.shared->wake.notify_all();
  });
  glfwSetCursorPosCallback(win, [](GLFWwindow* w, double x, double y) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    const float dx = float(x - in.lastX), dy = float(y - in.lastY);
    in.lastX = x, in.lastY = y;
    const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
        (shift && glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)) {
      in.camera->pan(dx, dy);
    } else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
      in.camera->orbit(dx, dy);
    }
  });

  std::thread sim(simulate, scene.value(), threads, std::ref(shared));
  sph::gl::MappedRing::Region drawn;
  uint32_t drawnCount = 0;
  glm::vec2 drawnRange{0, 1};
  int frames = 0, shots = 0;
  double fps = 0;
  auto fpsStart = Clock::now();
  const auto runStart = Clock::now();
  while (!glfwWindowShouldClose(win)) {
    glfwPollEvents();
    ctx.value()->updateSize();
    {
      std::lock_guard lock(shared.mutex);
      if (shared.filled.index >= 0) {
        drawn = shared.filled, drawnCount = shared.filledCount, drawnRange = shared.filledRange;
        shared.filled = {};
      }
    }
    bool offer = false;
    uint32_t want = count;
    {
      std::lock_guard lock(shared.mutex);
      offer = shared.offered.index < 0;
      // A quarter extra, so an emitting scene's next frames still fit.
      want = std::max(count, shared.liveCount + shared.liveCount / 4);
      if (shared.returned.index >= 0) {
        renderer.value()->spheres().ring().release(shared.returned);
        shared.returned = {};
      }
    }
    if (offer) {
      // Acquire waits for the region's fence: the GPU is done with it before the simulation may write it.
      // A scene that emits outgrows the ring; the grown ring replaces the old one (and what was on screen).
      const std::size_t generation = renderer.value()->spheres().ringGeneration();
      sph::gl::MappedRing::Region r = renderer.value()->spheres().acquire(want);
      if (renderer.value()->spheres().ringGeneration() != generation) {
        drawn = {}, drawnCount = 0;
        std::lock_guard lock(shared.mutex);
        shared.filled = {};
      }
      if (r.index == drawn.index && drawn.index >= 0) {
        // Never hand out the region on screen; skip it (it comes round again next frame).
        renderer.value()->spheres().ring().release(r);
      } else {
        std::lock_guard lock(shared.mutex);
        shared.offered = r;
        shared.wake.notify_all();
      }
    }
    char text[256];
    {
      std::lock_guard lock(shared.mutex);
      if (!shared.poses.empty()) renderer.value()->updatePoses(shared.poses);
      std::snprintf(text, sizeof text,
                    "%.0f fps   sim %.2f ms/step   %u particles   sim/wall %.2f   t = %.2f s%s\n"
                    "[space] pause [N] step [R] reset [T] %s [Q] %s [M] %s [C] colour: %s [S] screenshot",
                    fps, shared.stepMs, drawnCount, shared.simPerWall, shared.simTime, shared.paused ? "  PAUSED" : "",
                    view.look == sph::gl::Look::Tea ? "tea" : "spheres", view.quality.name.c_str(),
                    view.mode == sph::gl::SphereMode::Impostor ? "impostors" : "icospheres",
                    view.colour == sph::gl::ColourBy::Speed ? "speed" : view.colour == sph::gl::ColourBy::Density ? "density" : "pressure");
    }
    if (drawn.index >= 0) {
      renderer.value()->renderRegion(*ctx.value(), camera, drawn, drawnCount, drawnRange, 0.5f * scene.value().fluid.spacing,
                                     view, text);
    }
    if (input.screenshot) {
      input.screenshot = false;
      std::filesystem::create_directories("out/screenshots");
      char name[64];
      std::snprintf(name, sizeof name, "out/screenshots/view_%03d.png", shots++);
      auto ok = sph::gl::writePng(name, sph::gl::readFramebuffer(0, ctx.value()->width(), ctx.value()->height()));
      std::printf("%s\n", ok ? name : ok.message().c_str());
    }
    const bool last = quitAfter > 0 && std::chrono::duration<double>(Clock::now() - runStart).count() > quitAfter;
    if (last) {
      if (!finalShot.empty()) {
        auto ok = sph::gl::writePng(finalShot, sph::gl::readFramebuffer(0, ctx.value()->width(), ctx.value()->height()));
        std::printf("%s\n", ok ? finalShot.c_str() : ok.message().c_str());
      }
      glfwSetWindowShouldClose(win, GLFW_TRUE);
    }
    ctx.value()->present();
    ++frames;
    const double dt = std::chrono::duration<double>(Clock::now() - fpsStart).count();
    if (dt > 0.5) fps = frames / dt, frames = 0, fpsStart = Clock::now();
  }
  {
    std::lock_guard lock(shared.mutex);
    shared.quit = true;
    shared.wake.notify_all();
  }
  sim.join();
  const int errors = ctx.value()->errorCount();
  if (errors > 0) std::fprintf(stderr, "teapour_view: %d GL errors\n", errors);
  return errors == 0 ? 0 : 1;
}
