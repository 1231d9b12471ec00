// ViewerPanel: the viewer's control panel (Dear ImGui, with its GLFW and OpenGL 3 back ends from Debian's
// libimgui-dev): the hand's tilt, refill and empty; pause, single frame, reset and time scale; the scene's
// effects, each switchable, and DFSPH's tolerance; the look, its preset, the caustics and the tea; recording; and an honest readout (frames per second, ms per step
// by stage, the simulated-to-wall ratio with what buys speed back when it falls behind, particles, the
// pot's and the cup's tea). It draws what a PanelModel holds and reports what the user asked for.
#pragma once

#include <string>
#include <vector>

#include "scene/scene_renderer.h"
#include "sph/status.h"

struct GLFWwindow;

namespace sph::gl {

/// What the panel shows (the viewer fills it each frame).
struct PanelModel {
  double fps = 0, simPerWall = 0, simTime = 0, timeScale = 1;
  uint32_t particles = 0;
  StageTimes stages;          ///< the last frame's stage times (sum over its steps)
  bool hand = false;          ///< the scene has a pot to tilt
  float angle = 0, pouring = 0;   ///< the pot's angle now, and where it starts to pour [deg]
  float flowMl = 0, potMl = 0, cupMl = 0;  ///< the spout's flow now [ml/s], tea left in the pot, in the cup [ml]
  bool paused = false, recording = false, steam = false;
  std::string recordPath;
  std::vector<std::string> effects;  ///< the scene's effects, in order
  std::vector<uint8_t> effectOn;     ///< each switched on
  float tolerance = -1;              ///< DFSPH's density tolerance (-1: WCSPH)
  float pourTemperature = 20;        ///< [deg C] of the tea the pot pours
  bool heat = false;                 ///< the scene lists heat (the temperature matters)
};

/// What the user asked for this frame.
struct PanelActions {
  bool tilt = false;
  float tiltTo = 0;
  bool refill = false, empty = false, pause = false, step = false, reset = false, record = false;
  float timeScale = 1;
  int tea = -1;     ///< a tea preset chosen: 0 black, 1 green, 2 milk
  int effect = -1;  ///< an effect switched (its index), to effectOn
  bool effectOn = true;
  float tolerance = -1;  ///< a new density tolerance (-1: unchanged)
  float pourTemperature = -1000;  ///< a new temperature for the poured tea (-1000: unchanged)
};

class ViewerPanel {
 public:
  /// Installs ImGui on the window (its callbacks chained after the viewer's own).
  explicit ViewerPanel(GLFWwindow* inWindow);
  ~ViewerPanel();
  ViewerPanel(const ViewerPanel&) = delete;
  ViewerPanel& operator=(const ViewerPanel&) = delete;
  /// Draws the panel over the framebuffer; ioView takes the look's settings.
  PanelActions draw(const PanelModel& inModel, ViewOptions& ioView);
  /// Whether ImGui has the mouse or the keyboard now (the viewer's own controls then stay still).
  static bool wantsMouse();
  static bool wantsKeyboard();
};

}  // namespace sph::gl
