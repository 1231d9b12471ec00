// teapour_view: the real-time viewer. The simulation runs on its own thread (with its own TaskPool of
// workers), decoupled from drawing: the GL thread hands it a free ring region, the simulation writes its
// particles straight into it after a frame's steps, and the GL thread draws the newest filled region. A
// slow frame never stalls the solver and a slow step never stalls drawing. `teapour_view --help` lists
// the flags (CLI11, tools/cli_options.h).
//
//   mouse: left drag orbit, right drag (or shift + left) pan, wheel zoom
//   keys:  space pause/run, N single frame, R reset, T tea/spheres, Q realtime/offline quality,
//          K caustics on/off, M impostors/icospheres, C colour by speed/density/pressure/temperature, S screenshot (out/screenshots/), Esc quit
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "capture/frame_capture.h"
#include "load_scene.h"
#include "io/frame_writer.h"
#include "io/input_log.h"
#include "io/scene_loader.h"
#include "particles/particle_store.h"
#include "core/parallel.h"
#include "app/viewer_panel.h"
#include "emitters/emitter.h"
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
  std::vector<float> filledXyz;  // the filled region's positions (x, then y, then z), for the tea's ellipsoids
  sph::AirField filledAir;       // the steam's air with that region (empty without steam)
  double simTime = 0, stepMs = 0, simPerWall = 0;
  std::vector<sph::Primitive> poses;  // the colliders as the simulation last left them (moving bodies)
  sph::StageTimes stages;             // the last frame's, for the panel
  // The hand (io/input_log.h): what the GL thread asks for waits here, and the simulation applies it at
  // its next frame boundary and logs it with that time, so a replay of the log reaches the same state.
  std::vector<sph::InputEvent> pending;
  sph::InputLog log;
  int hand = -1;          // the collider the hand tilts (the first emitter's, with a motion); -1: none
  float angle = 0.0f;     // its angle now [deg]
  float pouring = 0.0f;   // the angle its emitter starts to pour at
  double stopAt = -1.0;   // --quit-at: the simulation advances no further than this
  bool stopped = false;   // it has reached stopAt
  bool filledFinal = false;  // the filled region holds the state it stopped at
  bool lockstep = false;     // --record: every simulated frame is handed over (drawn) before the next
  bool handedOver = true;    // the GL thread has taken the last simulated frame
  uint64_t hash = 0;      // the state hash when it stopped
  uint32_t particles = 0;
  float flowMl = 0, potMl = 0, cupMl = 0;  // the panel's tea: the spout's flow now, left in the pot, in the cup
  double timeScale = 1.0; // the simulation keeps to at most this much simulated time per wall second
  std::vector<uint8_t> effectOn;  // each of the scene's effects switched on
  float tolerance = -1.0f;        // DFSPH's density tolerance now (-1: WCSPH)
  float pourTemperature = 20.0f;  // of what the emitters pour [deg C]
};

/// The box of the first still mesh (the cup), for the panel's "in the cup".
void cupBounds(const sph::World& inWorld, sph::Vec3& outLo, sph::Vec3& outHi) {
  outLo = {1, 1, 1}, outHi = {0, 0, 0};
  for (std::size_t k = 0; k < inWorld.primitives().size(); ++k) {
    const sph::Primitive& p = inWorld.primitives()[k];
    if (p.kind != sph::Primitive::Kind::Mesh || inWorld.scene().colliders[k].motion.active()) continue;
    outLo = {1e30f, 1e30f, 1e30f}, outHi = {-1e30f, -1e30f, -1e30f};
    for (const sph::Vec3& q : p.surface->positions) {
      const sph::Vec3 w = p.origin + p.toWorld(q);
      outLo = {std::min(outLo.x, w.x), std::min(outLo.y, w.y), std::min(outLo.z, w.z)};
      outHi = {std::max(outHi.x, w.x), std::max(outHi.y, w.y), std::max(outHi.z, w.z)};
    }
    return;
  }
}

/// The collider a hand tilts: the first emitter's body when that has a motion.
int handCollider(const sph::SceneDesc& inScene) {
  for (const sph::EmitterDesc& e : inScene.emitters)
    if (e.collider >= 0 && inScene.colliders[e.collider].motion.active()) return e.collider;
  return -1;
}

void simulate(const sph::SceneDesc& inScene, int inThreads, const sph::InputLog* inScript, Shared& ioShared) {
  auto created = sph::World::create(inScene, inThreads);
  std::unique_ptr<sph::World> world = std::move(created.value());
  auto wallStart = Clock::now();
  double simStart = 0;
  // Frames at the scene's rate, each landing on frame / rate (as teapour_render --replay steps them).
  const sph::FrameTimes frames{1e30, inScene.frameRate};
  int frame = 0;
  std::size_t scripted = 0;
  sph::Vec3 cupLo, cupHi;
  cupBounds(*world, cupLo, cupHi);
  // The time scale's anchor: from here, simulated time may run at most timeScale x the wall clock.
  auto scaleWall = Clock::now();
  double scaleSim = 0.0, scale = 1.0;
  while (true) {
    bool advance = false;
    {
      std::unique_lock lock(ioShared.mutex);
      ioShared.wake.wait_for(lock, std::chrono::milliseconds(ioShared.paused || ioShared.stopped ? 50 : 0));
      if (ioShared.quit) return;
      if (ioShared.reset) {
        ioShared.reset = false;
        world = std::move(sph::World::create(inScene, inThreads).value());
        simStart = 0, frame = 0, scripted = 0;
        wallStart = Clock::now();
        ioShared.log = {};
        ioShared.pending.clear();
      }
      // A script's events come due as if by hand.
      while (inScript && scripted < inScript->events.size() && inScript->events[scripted].time <= world->time() + 1e-9)
        ioShared.pending.push_back(inScript->events[scripted++]);
      for (sph::InputEvent e : ioShared.pending) {
        e.time = world->time();
        if (auto ok = sph::applyInput(*world, e); ok) ioShared.log.events.push_back(e);
        else std::fprintf(stderr, "teapour_view: %s", ok.message().c_str());
      }
      ioShared.pending.clear();
      const bool atStop = ioShared.stopAt >= 0.0 && world->time() >= ioShared.stopAt - 1e-9;
      if (atStop && !ioShared.stopped) {
        ioShared.stopped = true;
        ioShared.hash = world->stateHash();
        ioShared.particles = world->particles().size();
      }
      advance = (!ioShared.paused || ioShared.stepOnce) && !atStop && (!ioShared.lockstep || ioShared.handedOver);
      ioShared.stepOnce = false;
    }
    if (advance) {
      world->resetStageTimes();
      world->advanceTo(frames.time(++frame));
      double wanted = 1.0;
      {
        std::lock_guard lock(ioShared.mutex);
        ioShared.handedOver = false;
        wanted = ioShared.timeScale;
      }
      if (wanted != scale) scale = wanted, scaleWall = Clock::now(), scaleSim = world->time();
      {  // real time at most: a demo that ran ahead of the wall clock would show the pour too fast
        const auto due = scaleWall + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>((world->time() - scaleSim) / scale));
        std::this_thread::sleep_until(due);
      }
    }
    std::lock_guard lock(ioShared.mutex);
    ioShared.poses = world->primitives();
    ioShared.liveCount = world->particles().size();
    if (ioShared.offered.index >= 0 && ioShared.offered.bytes.size() >= world->particles().size() * 16) {
      ioShared.filledRange = sph::gl::SphereRenderer::writeInstances(world->pool(), world->particles(), ioShared.colour,
                                                                    ioShared.offered.bytes);
      ioShared.filled = ioShared.offered;
      ioShared.filledFinal = ioShared.stopped;
      ioShared.filledCount = world->particles().size();
      // A copy of the positions (12 bytes a particle) lets the GL thread shape the tea's ellipsoids
      // without reading the write-only ring.
      const sph::ParticleStore& p = world->particles();
      const uint32_t n = p.size();
      ioShared.filledXyz.resize(std::size_t(n) * 3);
      std::copy_n(p.floats(sph::ParticleStore::kPosX), n, ioShared.filledXyz.begin());
      std::copy_n(p.floats(sph::ParticleStore::kPosY), n, ioShared.filledXyz.begin() + n);
      std::copy_n(p.floats(sph::ParticleStore::kPosZ), n, ioShared.filledXyz.begin() + 2 * std::size_t(n));
      // And of the air (the mist is what is drawn), which the next air step overwrites.
      if (const sph::AirField* air = world->airField()) ioShared.filledAir = *air;
      ioShared.offered = {};
    } else if (ioShared.offered.index >= 0) {
      ioShared.returned = ioShared.offered;
      ioShared.offered = {};
    }
    const sph::StageTimes& t = world->stageTimes();
    ioShared.stages = t;
    ioShared.effectOn.resize(world->effects().size());
    for (std::size_t k = 0; k < world->effects().size(); ++k) ioShared.effectOn[k] = world->effectOn(k);
    ioShared.tolerance = inScene.solver.type == sph::SolverType::Dfsph ? world->scene().solver.densityTolerance : -1.0f;
    if (!world->scene().emitters.empty()) ioShared.pourTemperature = world->scene().emitters[0].temperature;
    if (ioShared.hand >= 0) ioShared.angle = world->angle(std::size_t(ioShared.hand));
    if (!world->emitters().empty()) {
      const sph::Emitter& e = world->emitters()[0];
      const sph::EmitterDesc& d = inScene.emitters[0];
      ioShared.flowMl = e.emittedVolume() < d.volume ? 1e6f * e.flowAt(ioShared.angle) : 0.0f;
      ioShared.potMl = float(1e6 * std::max(0.0, double(d.volume) - e.emittedVolume()));
    }
    {
      const sph::ParticleStore& p = world->particles();
      uint32_t in = 0;
      for (uint32_t i = 0; i < p.size(); ++i) {
        const float x = p.floats(sph::ParticleStore::kPosX)[i], y = p.floats(sph::ParticleStore::kPosY)[i],
                    z = p.floats(sph::ParticleStore::kPosZ)[i];
        in += x > cupLo.x && x < cupHi.x && y > cupLo.y && y < cupHi.y && z > cupLo.z && z < cupHi.z ? 1 : 0;
      }
      const double s = inScene.fluid.spacing;
      ioShared.cupMl = float(1e6 * in * s * s * s);
    }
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

struct ViewerOptions {
  sph::cli::CommonOptions common;
  int look = 1, quality = 0;  // indices into the choices of addOptions
  bool debug = false;
  double quitAfter = -1;  // wall seconds; for scripted runs and tests
  double quitAt = -1;     // simulated seconds
  bool noPanel = false;
  std::string screenshot, record, script;
};

void addOptions(CLI::App& ioApp, ViewerOptions& ioO) {
  sph::cli::addScene(ioApp, ioO.common);
  sph::cli::addThreads(ioApp, ioO.common);
  sph::cli::addChoice(ioApp, "--look", ioO.look, {"spheres", "tea"}, "tea (default) or spheres");
  sph::cli::addChoice(ioApp, "--quality", ioO.quality, {"realtime", "offline"}, "the tea look's preset (default realtime)");
  ioApp.add_flag("--debug", ioO.debug, "a GL debug context (KHR_debug messages)");
  ioApp.add_option("--quit-after", ioO.quitAfter, "close after this many wall seconds")->check(CLI::Range(1e-3, 1e6));
  ioApp.add_option("--screenshot", ioO.screenshot, "with --quit-after or --quit-at: the last frame as this PNG");
  ioApp.add_option("--quit-at", ioO.quitAt, "close when the simulation reaches this time [s], printing its state hash")
      ->check(CLI::Range(1e-3, 1e6));
  ioApp.add_option("--record", ioO.record,
                   "write what is shown to this MP4 (one video frame per simulated frame) and the hand's input log "
                   "beside it (.inputs), for teapour_render --replay");
  ioApp.add_flag("--no-panel", ioO.noPanel, "leave out the control panel (the readout line stays)");
  ioApp.add_option("--script", ioO.script, "play an input log's events as if by hand (tests, demos)")
      ->check(CLI::ExistingFile);
  ioApp.footer("mouse: left drag orbit, right drag or shift+left pan, wheel zoom\n"
               "keys: space pause, N single frame, R reset, T tea/spheres, Q quality, K caustics, M sphere mode,\n"
               "      C colouring, S screenshot, Esc quit; the hand: Up/Down tilt the pot 5 degrees, F refill, E empty");
}

void onKey(GLFWwindow* inWin, int inKey, int, int inAction, int) {
  if (inAction != GLFW_PRESS && inAction != GLFW_REPEAT) return;
  if (sph::gl::ViewerPanel::wantsKeyboard()) return;
  Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(inWin));
  std::lock_guard lock(in.shared->mutex);
  Shared& sh = *in.shared;
  // The hand: the first tilt takes the pot from its keyframes; each press turns it 5 degrees more.
  auto tilt = [&](float inBy) {
    if (sh.hand < 0) return;
    const float from = sh.pending.empty() || sh.pending.back().kind != sph::InputEvent::Kind::Tilt ? sh.angle : sh.pending.back().degrees;
    sh.pending.push_back({sph::InputEvent::Kind::Tilt, 0.0, sh.hand, std::clamp(from + inBy, -10.0f, 120.0f)});
  };
  if (inKey == GLFW_KEY_UP || inKey == GLFW_KEY_DOWN) {
    tilt(inKey == GLFW_KEY_UP ? 5.0f : -5.0f);
    sh.wake.notify_all();
    return;
  }
  if (inAction != GLFW_PRESS) return;
  switch (inKey) {
    case GLFW_KEY_F: sh.pending.push_back({sph::InputEvent::Kind::Refill}); break;
    case GLFW_KEY_E: sh.pending.push_back({sph::InputEvent::Kind::Empty}); break;
    case GLFW_KEY_SPACE: in.shared->paused = !in.shared->paused; break;
    case GLFW_KEY_N: in.shared->paused = true, in.shared->stepOnce = true; break;
    case GLFW_KEY_R: in.shared->reset = true; break;
    case GLFW_KEY_T: in.view->look = in.view->look == sph::gl::Look::Tea ? sph::gl::Look::Spheres : sph::gl::Look::Tea; break;
    case GLFW_KEY_Q: {
      const bool caustics = in.view->quality.caustics;
      in.view->quality = sph::gl::qualityPreset(in.view->quality.name == "realtime" ? "offline" : "realtime").value();
      in.view->quality.caustics = caustics;
      break;
    }
    case GLFW_KEY_K: in.view->quality.caustics = !in.view->quality.caustics; break;
    case GLFW_KEY_M:
      in.view->mode = in.view->mode == sph::gl::SphereMode::Impostor ? sph::gl::SphereMode::Icosphere : sph::gl::SphereMode::Impostor;
      break;
    case GLFW_KEY_C:
      in.shared->colour = static_cast<sph::gl::ColourBy>((int(in.shared->colour) + 1) % sph::gl::kColourByCount);
      in.view->colour = in.shared->colour;
      break;
    case GLFW_KEY_S: in.screenshot = true; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(inWin, GLFW_TRUE); break;
    default: break;
  }
  in.shared->wake.notify_all();
}

void installInput(GLFWwindow* ioWin, Input& ioInput) {
  glfwSetWindowUserPointer(ioWin, &ioInput);
  glfwSetScrollCallback(ioWin, [](GLFWwindow* w, double, double dy) {
    if (sph::gl::ViewerPanel::wantsMouse()) return;
    static_cast<Input*>(glfwGetWindowUserPointer(w))->camera->zoom(float(dy));
  });
  glfwSetKeyCallback(ioWin, onKey);
  glfwSetCursorPosCallback(ioWin, [](GLFWwindow* w, double x, double y) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    const float dx = float(x - in.lastX), dy = float(y - in.lastY);
    in.lastX = x, in.lastY = y;
    if (sph::gl::ViewerPanel::wantsMouse()) return;
    const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
        (shift && glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)) {
      in.camera->pan(dx, dy);
    } else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
      in.camera->orbit(dx, dy);
    }
  });
}

/// The GL thread's side of the ring hand-off: what is on screen, and how big an offer must be.
struct Drawn {
  sph::gl::MappedRing::Region region;
  uint32_t count = 0;
  glm::vec2 range{0, 1};
  std::vector<float> xyz;  // its positions, for the tea's ellipsoids
  sph::AirField air;       // the steam's air of the same frame
  bool fresh = false;      // taken this frame: its ellipsoids are still to be made
  bool final = false;      // the state the simulation stopped at (--quit-at)
};

/// Takes the newest filled region, releases a returned one, and offers the simulation a free region when
/// it has none (acquire waits for the region's fence: the GPU is done with it before it is written).
void exchangeRegions(sph::gl::SceneRenderer& ioRenderer, Shared& ioShared, uint32_t inInitialCount, Drawn& ioDrawn) {
  bool offer = false, took = false;
  // A frame counts as handed over (--record's lockstep) once it is sure to be drawn: after the ring's
  // growth below, which drops what it held.
  auto handOver = [&]() {
    if (!took || ioDrawn.region.index < 0) return;
    std::lock_guard lock(ioShared.mutex);
    ioShared.handedOver = true;
    ioShared.wake.notify_all();
  };
  uint32_t want = inInitialCount;
  {
    std::lock_guard lock(ioShared.mutex);
    if (ioShared.filled.index >= 0) {
      ioDrawn.region = ioShared.filled;
      ioDrawn.count = ioShared.filledCount;
      ioDrawn.range = ioShared.filledRange;
      ioDrawn.xyz.swap(ioShared.filledXyz);
      std::swap(ioDrawn.air, ioShared.filledAir);
      ioDrawn.fresh = true;
      ioDrawn.final = ioShared.filledFinal;
      took = true;
      ioShared.filled = {};
    }
    offer = ioShared.offered.index < 0;
    // A quarter extra, so an emitting scene's next frames still fit.
    want = std::max(inInitialCount, ioShared.liveCount + ioShared.liveCount / 4);
    if (ioShared.returned.index >= 0) {
      ioRenderer.spheres().ring().release(ioShared.returned);
      ioShared.returned = {};
    }
  }
  if (!offer) return handOver();
  // A scene that emits outgrows the ring; the grown ring replaces the old one (and what was on screen).
  const std::size_t generation = ioRenderer.spheres().ringGeneration();
  sph::gl::MappedRing::Region r = ioRenderer.spheres().acquire(want);
  if (ioRenderer.spheres().ringGeneration() != generation) {
    ioDrawn = {};
    std::lock_guard lock(ioShared.mutex);
    ioShared.filled = {};
  }
  if (r.index == ioDrawn.region.index && ioDrawn.region.index >= 0) {
    // Never hand out the region on screen; skip it (it comes round again next frame).
    ioRenderer.spheres().ring().release(r);
  } else {
    std::lock_guard lock(ioShared.mutex);
    ioShared.offered = r;
    ioShared.wake.notify_all();
  }
  handOver();
}

std::string readout(const Shared& inShared, const sph::gl::ViewOptions& inView, double inFps, uint32_t inCount) {
  char text[256];
  std::snprintf(text, sizeof text,
                "%.0f fps   sim %.2f ms/step   %u particles   sim/wall %.2f   t = %.2f s%s\n"
                "[space] pause [N] step [R] reset [T] %s [Q] %s [K] caustics %s [M] %s [C] colour: %s [S] screenshot",
                inFps, inShared.stepMs, inCount, inShared.simPerWall, inShared.simTime, inShared.paused ? "  PAUSED" : "",
                inView.look == sph::gl::Look::Tea ? "tea" : "spheres", inView.quality.name.c_str(),
                inView.quality.caustics ? "on" : "off", inView.mode == sph::gl::SphereMode::Impostor ? "impostors" : "icospheres",
                inView.colour == sph::gl::ColourBy::Speed     ? "speed"
                : inView.colour == sph::gl::ColourBy::Density ? "density"
                : inView.colour == sph::gl::ColourBy::Temperature ? "temperature"
                                                              : "pressure");
  return text;
}

int fail(const std::string& inMsg) {
  std::fprintf(stderr, "teapour_view: %s\n", inMsg.c_str());
  return sph::cli::kBadInput;
}

bool saveScreenshot(const std::string& inPath, const sph::gl::Context& inCtx) {
  auto ok = sph::gl::writePng(inPath, sph::gl::readFramebuffer(0, inCtx.width(), inCtx.height()));
  std::printf("%s\n", ok ? inPath.c_str() : ok.message().c_str());
  return bool(ok);
}

/// A recording in progress (--record or the panel's button): the MP4 and, at its end, the input log beside it.
struct Recorder {
  sph::gl::FrameCapture capture;
  std::string path;
  bool on = false;
  int frames = 0;
  int width = 0, height = 0;
  float fps = 30.0f;  // the scene's frame rate: one video frame per simulated frame

  /// The input log's path: the MP4's with .inputs.
  std::string logPath() const { return path.substr(0, path.rfind('.')) + ".inputs"; }
  sph::Result<bool> start(const std::string& inPath, int inWidth, int inHeight, Shared& ioShared) {
    if (!sph::gl::haveFfmpeg()) return sph::Errors{"recording needs ffmpeg on the PATH (apt-get install ffmpeg)"};
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(inPath).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) return sph::Errors{inPath + ": cannot create " + parent.string() + " (" + ec.message() + ")"};
    if (auto ok = capture.open("", inWidth, inHeight, fps, inPath); !ok) return ok;
    path = inPath, on = true, frames = 0, width = inWidth, height = inHeight;
    std::lock_guard lock(ioShared.mutex);
    ioShared.lockstep = true;
    return true;
  }
  /// Ends the MP4 and writes the log of every event since the run began (a replay starts at t = 0).
  int stop(Shared& ioShared, const std::string& inScene) {
    if (!on) return 0;
    on = false;
    const std::string closed = capture.close();
    sph::InputLog log;
    {
      std::lock_guard lock(ioShared.mutex);
      ioShared.lockstep = false;
      log = ioShared.log;
      log.end = ioShared.simTime;
    }
    if (auto ok = sph::writeInputLog(logPath(), log); !ok) {
      std::fputs(ok.message().c_str(), stderr);
      return sph::cli::kOutputFailure;
    }
    std::printf("recorded %s (%d frames)%s and %s (replay: teapour_render %s --replay %s)\n", path.c_str(), frames,
                closed.empty() ? "" : (" (" + closed + ")").c_str(), logPath().c_str(), inScene.c_str(), logPath().c_str());
    return 0;
  }
};

/// The GL thread's loop until the window closes; the simulation runs on its own thread meanwhile.
void drawLoop(sph::gl::Context& ioCtx, sph::gl::SceneRenderer& ioRenderer, Input& ioInput, const ViewerOptions& inO,
              float inRadius, uint32_t inInitialCount, Recorder& ioRecord, sph::gl::ViewerPanel* ioPanel, bool inSteam,
              const std::vector<sph::EffectDesc>& inEffects) {
  Shared& shared = *ioInput.shared;
  GLFWwindow* win = ioCtx.window();
  Drawn drawn;
  int recordings = 0;
  long drawnFrames = 0;
  int frames = 0, shots = 0;
  double fps = 0;
  auto fpsStart = Clock::now();
  const auto runStart = Clock::now();
  while (!glfwWindowShouldClose(win)) {
    glfwPollEvents();
    ioCtx.updateSize();
    exchangeRegions(ioRenderer, shared, inInitialCount, drawn);
    std::string text;
    {
      std::lock_guard lock(shared.mutex);
      if (!shared.poses.empty()) ioRenderer.updatePoses(shared.poses);
      text = readout(shared, *ioInput.view, fps, drawn.count);
    }
    if (drawn.region.index >= 0) {
      if (drawn.fresh && drawn.xyz.size() == std::size_t(drawn.count) * 3) {
        const float* x = drawn.xyz.data();
        ioRenderer.prepareEllipsoids(x, x + drawn.count, x + 2 * std::size_t(drawn.count), drawn.count, inRadius, *ioInput.view);
      }
      const bool fresh = drawn.fresh;
      drawn.fresh = false;
      ioRenderer.setAir(drawn.air.cells() > 0 ? &drawn.air : nullptr);
      ioRenderer.renderRegion(ioCtx, *ioInput.camera, drawn.region, drawn.count, drawn.range, inRadius, *ioInput.view, text);
      // Recording: one video frame per simulated frame, as shown (before the panel is drawn over it).
      if (ioRecord.on && fresh) {
        if (auto ok = ioRecord.capture.write(sph::gl::readFramebuffer(0, ioRecord.width, ioRecord.height), ioRecord.frames++); !ok) {
          std::fprintf(stderr, "teapour_view: recording: %s", ok.message().c_str());
          ioRecord.stop(shared, inO.common.scene);
        }
      }
    }
    if (ioPanel) {
      sph::gl::PanelModel m;
      {
        std::lock_guard lock(shared.mutex);
        m.fps = fps, m.simPerWall = shared.simPerWall, m.simTime = shared.simTime, m.timeScale = shared.timeScale;
        m.particles = drawn.count, m.stages = shared.stages, m.hand = shared.hand >= 0, m.angle = shared.angle;
        m.pouring = shared.pouring, m.flowMl = shared.flowMl, m.potMl = shared.potMl, m.cupMl = shared.cupMl;
        m.paused = shared.paused;
        m.effectOn = shared.effectOn;
        m.tolerance = shared.tolerance;
        m.pourTemperature = shared.pourTemperature;
      }
      for (const sph::EffectDesc& e : inEffects) m.effects.push_back(e.type), m.heat = m.heat || e.type == "heat";
      m.effectOn.resize(m.effects.size(), 1);
      m.recording = ioRecord.on, m.recordPath = ioRecord.on ? ioRecord.path : "", m.steam = inSteam;
      const sph::gl::PanelActions a = ioPanel->draw(m, *ioInput.view);
      if (a.tea >= 0 && ioRenderer.realistic()) {
        const sph::TeaDesc t = sph::teaPreset(a.tea == 0 ? "black" : a.tea == 1 ? "green" : "milk").value();
        sph::gl::FluidLook& look = ioRenderer.realistic()->look();
        look.absorption = {t.absorption.x, t.absorption.y, t.absorption.z};
        look.scattering = t.scattering;
        look.scatterColour = {t.scatterColour.x, t.scatterColour.y, t.scatterColour.z};
      }
      if (a.record) {
        if (ioRecord.on) {
          ioRecord.stop(shared, inO.common.scene);
        } else {
          char name[64];
          std::snprintf(name, sizeof name, "out/recordings/pour_%03d.mp4", recordings++);
          if (auto ok = ioRecord.start(name, ioCtx.width(), ioCtx.height(), shared); !ok)
            std::fprintf(stderr, "teapour_view: %s", ok.message().c_str());
        }
      }
      std::lock_guard lock(shared.mutex);
      if (a.tilt && shared.hand >= 0) shared.pending.push_back({sph::InputEvent::Kind::Tilt, 0.0, shared.hand, a.tiltTo});
      if (a.refill) shared.pending.push_back({sph::InputEvent::Kind::Refill});
      if (a.empty) shared.pending.push_back({sph::InputEvent::Kind::Empty});
      if (a.effect >= 0) shared.pending.push_back({sph::InputEvent::Kind::Effect, 0.0, a.effect, a.effectOn ? 1.0f : 0.0f});
      if (a.tolerance > 0.0f) shared.pending.push_back({sph::InputEvent::Kind::Tolerance, 0.0, 0, a.tolerance});
      if (a.pourTemperature > -100.0f)
        shared.pending.push_back({sph::InputEvent::Kind::Temperature, 0.0, 0, a.pourTemperature});
      if (a.pause) shared.paused = !shared.paused;
      if (a.step) shared.paused = true, shared.stepOnce = true;
      if (a.reset) shared.reset = true;
      shared.timeScale = a.timeScale;
      shared.wake.notify_all();
    }
    if (ioInput.screenshot) {
      ioInput.screenshot = false;
      std::filesystem::create_directories("out/screenshots");
      char name[64];
      std::snprintf(name, sizeof name, "out/screenshots/view_%03d.png", shots++);
      saveScreenshot(name, ioCtx);
    }
    // --quit-at: the state it stopped at is on screen.
    const bool stopped = drawn.final && drawn.region.index >= 0;
    if (stopped || (inO.quitAfter > 0 && std::chrono::duration<double>(Clock::now() - runStart).count() > inO.quitAfter)) {
      if (!inO.screenshot.empty()) saveScreenshot(inO.screenshot, ioCtx);
      glfwSetWindowShouldClose(win, GLFW_TRUE);
    }
    ioCtx.present();
    ++frames, ++drawnFrames;
    const double dt = std::chrono::duration<double>(Clock::now() - fpsStart).count();
    if (dt > 0.5) fps = frames / dt, frames = 0, fpsStart = Clock::now();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - runStart).count();
  std::printf("drew %ld frames in %.1f s (%.1f per second)\n", drawnFrames, wall, wall > 0 ? drawnFrames / wall : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"teapour_view: the real-time viewer. exit status: 0 done, 1 GL trouble, 2 bad input", "teapour_view"};
  ViewerOptions o;
  addOptions(app, o);
  if (const int status = sph::cli::parse(app, argc, argv); status >= 0) return status;
  std::optional<sph::SceneDesc> scene = sph::cli::loadSceneOrReport(o.common);
  if (!scene) return sph::cli::kBadInput;
  auto probe = sph::World::create(scene.value(), 1);  // validates the scene once, for the camera and colliders
  if (!probe) {
    std::fputs(probe.message().c_str(), stderr);
    return sph::cli::kBadInput;
  }
  auto ctx = sph::gl::Context::createWindow(1280, 720, ("teapour - " + scene.value().name).c_str(), o.debug);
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
  renderer.value()->setAir(nullptr);  // the probe's air goes with it; the drawn frames bring their own
  probe.value().reset();
  Shared shared;
  sph::gl::OrbitCamera camera = renderer.value()->defaultCamera();
  sph::gl::ViewOptions view;
  view.look = static_cast<sph::gl::Look>(o.look);
  view.quality = sph::gl::qualityPreset(o.quality == 0 ? "realtime" : "offline").value();
  Input input{&camera, &shared, &view};
  installInput(ctx.value()->window(), input);
  shared.hand = handCollider(scene.value());
  for (const sph::EmitterDesc& e : scene.value().emitters)
    if (e.collider == shared.hand) shared.pouring = e.startAngle;
  shared.stopAt = o.quitAt;
  shared.lockstep = !o.record.empty();
  std::optional<sph::InputLog> script;
  if (!o.script.empty()) {
    auto read = sph::readInputLog(o.script);
    if (!read) {
      std::fputs(read.message().c_str(), stderr);
      return sph::cli::kBadInput;
    }
    script = std::move(read.value());
  }
  Recorder record;
  record.fps = scene.value().frameRate;
  if (!o.record.empty())
    if (auto ok = record.start(o.record, ctx.value()->width(), ctx.value()->height(), shared); !ok)
      return fail(ok.message().substr(0, ok.message().size() - 1));
  const bool steam = std::any_of(scene.value().effects.begin(), scene.value().effects.end(),
                                 [](const sph::EffectDesc& inE) { return inE.type == "steam"; });
  std::optional<sph::gl::ViewerPanel> panel;
  if (!o.noPanel) panel.emplace(ctx.value()->window());
  std::thread sim(simulate, scene.value(), o.common.threads, script ? &*script : nullptr, std::ref(shared));
  drawLoop(*ctx.value(), *renderer.value(), input, o, 0.5f * scene.value().fluid.spacing, count, record,
           panel ? &*panel : nullptr, steam, scene.value().effects);
  {
    std::lock_guard lock(shared.mutex);
    shared.quit = true;
    shared.lockstep = false;
    shared.wake.notify_all();
  }
  sim.join();
  const int status = record.stop(shared, o.common.scene);
  if (shared.stopped)
    std::printf("stopped at t = %.4f s: %u particles, final state hash %016llx\ncup %.1f ml, pot %.1f ml left\n",
                shared.simTime, shared.particles, static_cast<unsigned long long>(shared.hash), shared.cupMl, shared.potMl);
  const int errors = ctx.value()->errorCount();
  if (errors > 0) std::fprintf(stderr, "teapour_view: %d GL errors\n", errors);
  return errors == 0 ? status : 1;
}
