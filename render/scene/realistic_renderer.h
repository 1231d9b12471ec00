// RealisticRenderer: the product look of a frame, as one sequence of passes over HDR targets:
//
//   shadow     the sun's depth map of the meshes (tea is translucent)        (shadow size², ortho)
//   caustics   the tea from the sun and the light it refracts               (CausticRenderer, shadow size²)
//   scene      porcelain, table and glass, lit and shadowed, with the tea's coloured shadow and its
//              caustics, multisampled                                        (RGBA16F, MSAA, resolved)
//   fluid      screen-space tea: depth, thickness, smoothing, composite      (FluidRenderer)
//   steam      the air grid's mist, ray-marched over the frame, where the scene lists steam
//                                                                            (SteamRenderer, half size)
//   tonemap    supersampling resolve, exposure, ACES, gamma                  (into the caller's framebuffer)
//
// Everything renders at the output size times the preset's supersampling factor. The sphere view stays
// in SceneRenderer as the debugging look.
#pragma once

#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "sph/result.h"
#include "fluid/caustic_renderer.h"
#include "fluid/fluid_renderer.h"
#include "fluid/steam_renderer.h"
#include "gl/program.h"
#include "gl/render_target.h"
#include "mesh/mesh_renderer.h"

namespace sph::gl {

/// A quality preset: what the realistic look spends per frame.
struct Quality {
  std::string name = "realtime";
  int supersample = 1;       ///< render at this multiple of the output size per axis, box-filtered down
  int msaa = 4;              ///< samples of the scene pass (meshes); 0 or 1: off
  int smoothIterations = 3;  ///< bilateral filter iterations on the fluid's depth
  int shadowSize = 1024;     ///< shadow map texels per side
  bool caustics = true;      ///< refracted sunlight (off: the tea's shadow is attenuated straight through)
  int causticSize = 512;     ///< texels per side of the sun's view of the tea and of the caustic map
  int photonGrid = 256;      ///< caustic photons per side of the sun's view
  bool anisotropic = true;   ///< particles as ellipsoids that follow the fluid (Yu & Turk 2013), where given
};

/// "realtime" (the viewer) or "offline" (frames and video); other names are an error naming both.
Result<Quality> qualityPreset(const std::string& inName);

/// CPU-side duration of each pass of the last frame (glFinish between passes), when profiling is on.
struct PassTimes {
  double shadow = 0, caustics = 0, scene = 0, fluidDepth = 0, thickness = 0, smooth = 0, composite = 0, steam = 0,
         tonemap = 0;
};

/// The camera and the particles of one frame.
struct RealisticFrame {
  glm::mat4 view{1.0f}, proj{1.0f};
  glm::vec3 eye{0.0f};
  GLuint buffer = 0;          ///< ring buffer holding the particles (16 bytes each)
  GLintptr offset = 0;
  uint32_t count = 0;
  float spacing = 0.0025f;    ///< the fluid's particle spacing (sizes the spheres, splats and filter)
  glm::vec3 lo{-1.0f}, hi{1.0f};  ///< the scene's bounds (the shadow map covers them)
  GLuint axes = 0;            ///< 0, or 3 vec4 semi-axes per particle: the tea drawn as ellipsoids
  const AirField* air = nullptr;  ///< the steam effect's air (its mist is drawn), or nullptr
};

/// Renders RealisticFrames.
class RealisticRenderer {
 public:
  static Result<std::unique_ptr<RealisticRenderer>> create();
  ~RealisticRenderer();
  /// Renders into inTargetFbo (0 = window) of the given size, with inMeshes' lit materials.
  Result<bool> render(const RealisticFrame& inFrame, const MeshRenderer& inMeshes, const Quality& inQuality,
                      GLuint inTargetFbo, int inWidth, int inHeight);
  /// The tea's colour, index of refraction and debugging switches; its sizes and filter iterations are
  /// set from the particle spacing and the preset each frame.
  FluidLook& look() { return m_look; }
  /// The steam's look.
  SteamLook& steamLook() { return m_steamLook; }
  /// The steam's passes of the last frame (tests).
  const SteamRenderer& steam() const { return *m_steam; }
  /// When on, render() waits for each pass and records its time in times().
  void setProfiling(bool inOn) { m_profile = inOn; }
  const PassTimes& times() const { return m_times; }
  /// The composite's HDR output (supersampled size), for tests.
  const RenderTarget& hdr() const { return m_hdr; }
  /// The tea's light maps of the last frame (tests).
  const CausticRenderer& caustics() const { return *m_caustics; }
  /// The camera's fluid passes of the last frame (tests).
  const FluidRenderer& fluid() const { return *m_fluid; }
  /// The sun: direction towards it (unit) and radiance scale.
  void setSun(glm::vec3 inDirection, glm::vec3 inColour) {
    m_sunDir = glm::normalize(inDirection);
    m_sunColour = inColour;
  }

 private:
  RealisticRenderer() = default;
  Result<bool> resize(int inWidth, int inHeight, const Quality& inQuality);
  /// The sun's depth map of the porcelain; returns the sun's view.
  SunView shadowPass(const RealisticFrame& inFrame, const MeshRenderer& inMeshes);
  /// The environment and the lit meshes (with the tea's light), multisampled, resolved into m_scene.
  void scenePass(const RealisticFrame& inFrame, const MeshRenderer& inMeshes, const SunView& inSun,
                 const FluidLook& inLook, const Quality& inQuality);
  /// m_hdr, box-filtered and tone mapped, into the caller's framebuffer.
  void tonemapPass(const Quality& inQuality, GLuint inTargetFbo, int inWidth, int inHeight);

  std::unique_ptr<FluidRenderer> m_fluid;
  std::unique_ptr<CausticRenderer> m_caustics;
  std::unique_ptr<SteamRenderer> m_steam;
  SteamLook m_steamLook;
  glm::mat4 m_lightViewProj{1.0f};
  Program m_tonemap, m_background;
  GLuint m_emptyVao = 0;
  RenderTarget m_shadow, m_sceneMsaa, m_scene, m_hdr;
  int m_msaa = -1;
  FluidLook m_look;
  bool m_profile = false;
  PassTimes m_times;
  glm::vec3 m_sunDir = glm::normalize(glm::vec3(-0.35f, -0.55f, 0.76f));
  glm::vec3 m_sunColour{2.6f, 2.45f, 2.25f};
};

}  // namespace sph::gl
