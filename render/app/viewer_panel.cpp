// The viewer's control panel; see viewer_panel.h.
#include "app/viewer_panel.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace sph::gl {

ViewerPanel::ViewerPanel(GLFWwindow* inWindow) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(inWindow, true);
  ImGui_ImplOpenGL3_Init("#version 450");
}

ViewerPanel::~ViewerPanel() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool ViewerPanel::wantsMouse() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse; }
bool ViewerPanel::wantsKeyboard() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard; }

PanelActions ViewerPanel::draw(const PanelModel& inM, ViewOptions& ioView) {
  PanelActions a;
  a.timeScale = float(inM.timeScale);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(10, 60), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("teapour");
  if (inM.hand) {
    ImGui::TextUnformatted("Pour by hand (Up/Down: 5 degrees)");
    float tilt = inM.angle;
    if (ImGui::SliderFloat("tilt [deg]", &tilt, 0.0f, 90.0f, "%.1f")) a.tilt = true, a.tiltTo = tilt;
    ImGui::Text("pours past %.0f deg: %.1f ml/s now", inM.pouring, inM.flowMl);
    ImGui::Text("pot %.0f ml left, cup %.0f ml", inM.potMl, inM.cupMl);
    a.refill = ImGui::Button("Refill the pot (F)");
    ImGui::SameLine();
    a.empty = ImGui::Button("Empty the cup (E)");
  }
  ImGui::Separator();
  a.pause = ImGui::Button(inM.paused ? "Run (space)" : "Pause (space)");
  ImGui::SameLine();
  a.step = ImGui::Button("Step (N)");
  ImGui::SameLine();
  a.reset = ImGui::Button("Reset (R)");
  ImGui::SliderFloat("time scale", &a.timeScale, 0.1f, 1.0f, "%.2f");
  // The scene's effects (an effect switched off runs nothing) and the density solve's tolerance.
  for (std::size_t k = 0; k < inM.effects.size(); ++k) {
    bool on = inM.effectOn[k] != 0;
    if (k > 0) ImGui::SameLine();
    if (ImGui::Checkbox(inM.effects[k].c_str(), &on)) a.effect = int(k), a.effectOn = on;
  }
  if (inM.tolerance > 0.0f) {
    float eta = inM.tolerance * 100.0f;
    if (ImGui::SliderFloat("density tol. [%]", &eta, 0.01f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
      a.tolerance = eta / 100.0f;
  }
  a.record = ImGui::Button(inM.recording ? "Stop recording" : "Record");
  if (!inM.recordPath.empty()) {
    ImGui::SameLine();
    ImGui::TextUnformatted(inM.recordPath.c_str());
  }
  ImGui::Separator();
  int look = ioView.look == Look::Tea ? 0 : 1;
  ImGui::RadioButton("tea", &look, 0);
  ImGui::SameLine();
  ImGui::RadioButton("spheres (T)", &look, 1);
  ioView.look = look == 0 ? Look::Tea : Look::Spheres;
  int preset = ioView.quality.name == "offline" ? 1 : 0;
  const int before = preset;
  ImGui::RadioButton("realtime", &preset, 0);
  ImGui::SameLine();
  ImGui::RadioButton("offline (Q)", &preset, 1);
  if (preset != before) {
    const bool caustics = ioView.quality.caustics;
    ioView.quality = qualityPreset(preset == 1 ? "offline" : "realtime").value();
    ioView.quality.caustics = caustics;
  }
  ImGui::Checkbox("caustics (K)", &ioView.quality.caustics);
  int tea = -1;
  ImGui::TextUnformatted("tea:");
  ImGui::SameLine();
  if (ImGui::SmallButton("black")) tea = 0;
  ImGui::SameLine();
  if (ImGui::SmallButton("green")) tea = 1;
  ImGui::SameLine();
  if (ImGui::SmallButton("milk")) tea = 2;
  a.tea = tea;
  if (inM.heat && inM.hand) {
    float t = inM.pourTemperature;
    if (ImGui::SliderFloat("poured at [C]", &t, 20.0f, 100.0f, "%.0f")) a.pourTemperature = t;
  }
  ImGui::Separator();
  // The readout, honest about real time: below 1 it says how far behind, and what buys speed back.
  ImGui::Text("%.0f fps   t = %.2f s   %u particles", inM.fps, inM.simTime, inM.particles);
  const bool behind = inM.simPerWall < 0.98 * inM.timeScale && !inM.paused;
  ImGui::TextColored(behind ? ImVec4(1.0f, 0.55f, 0.3f, 1.0f) : ImVec4(0.6f, 1.0f, 0.6f, 1.0f), "%.2fx real time%s",
                     inM.simPerWall, behind ? ": behind the wall clock" : "");
  if (behind)
    ImGui::TextWrapped("Faster: the realtime preset, caustics off, the spheres look%s, a looser density "
                       "tolerance, or fewer programs busy beside it.",
                       inM.steam ? ", steam (and heat) switched off" : "");
  const double steps = std::max<double>(1, double(inM.stages.steps));
  if (ImGui::CollapsingHeader("ms per step by stage")) {
    for (const StageTimes::Stage& s : StageTimes::kStages) ImGui::Text("%-18s %7.3f", s.name, inM.stages.*s.field / steps);
    ImGui::Text("%-18s %7.3f  (%llu steps this frame)", "total", inM.stages.total / steps,
                static_cast<unsigned long long>(inM.stages.steps));
  }
  ImGui::End();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return a;
}

}  // namespace sph::gl
