// SteamRenderer: the mist of the steam effect's air grid (sph/air_field.h) drawn into the tea look, in
// three passes after the tea's composite:
//
//   light      compute: the sun's transmittance through the mist to every cell     (3-D R16F, grid size)
//   march      per pixel of a half-size target: the view ray through the grid, stopped at the meshes'
//              and the tea's depth; sun (Henyey-Greenstein, shadow map, self-shadowing) and room light
//              scattered towards the eye; transmittance                                 (RGBA16F, half)
//   composite  filtered up over the frame: frame * transmittance + scattered light       (blend)
//
// Mist is liquid water in droplets of a few micrometres: its extinction per kilogram is 3 Q / (4 rho_w r)
// with the extinction efficiency Q = 2 of droplets much larger than the wavelength (van de Hulst 1957,
// "Light scattering by small particles", sec. 8.22), 1000 m^2/kg at the default r = 1.5 um; they scatter, barely absorb
// (albedo 1), mostly forwards.
#pragma once

#include <memory>

#include <glm/glm.hpp>

#include "gl/program.h"
#include "gl/render_target.h"
#include "sph/air_field.h"
#include "sph/result.h"

namespace sph::gl {

/// How the mist looks, and the room's light on it (render/shaders/lighting.glsl's room): the light the
/// porcelain gets from every direction as isotropic light, and the window's excess over it as a second
/// directional light, whose forward lobe makes steam in front of the window glow.
struct SteamLook {
  float dropletRadius = 1.5e-6f;             ///< [m] mist droplets (fresh condensation: 1-10 um)
  float anisotropy = 0.75f;                  ///< Henyey-Greenstein g of water droplets
  /// lighting.glsl's ambient() (irradiance / pi, the porcelain's room light) averaged over the sphere.
  glm::vec3 ambient{0.41f, 0.40f, 0.395f};
  /// The window seen from the table: 1.8 x 1.6 m of overcast sky (radiance about 4.8) centred 2.5 m away
  /// in -x and 0.75 m up, 0.4 sr; its excess over the ambient, (4.8 - 0.4) 0.4: irradiance about 1.76.
  glm::vec3 windowDir{-0.958f, 0.0f, 0.287f};
  glm::vec3 windowIrradiance{1.72f, 1.76f, 1.80f};
  /// Extinction per kilogram of mist [m^2/kg].
  float extinction() const { return 3.0f * 2.0f / (4.0f * 1000.0f * dropletRadius); }
};

/// What one frame of steam needs.
struct SteamInput {
  const AirField* air = nullptr;
  glm::mat4 view{1.0f}, proj{1.0f};
  glm::vec3 eye{0.0f};
  GLuint sceneDepth = 0;  ///< window depth of the meshes (single-sample)
  GLuint teaDepth = 0;    ///< the tea's eye depth [m], 0 where none (0: no tea)
  GLuint shadow = 0;      ///< the sun's depth map (compare mode)
  glm::mat4 lightViewProj{1.0f};
  glm::vec3 sunDir{0, 0, 1}, sunColour{1.0f};
};

class SteamRenderer {
 public:
  static Result<std::unique_ptr<SteamRenderer>> create();
  ~SteamRenderer();
  /// Sizes the march target to half of a frame of inWidth x inHeight.
  Result<bool> resize(int inWidth, int inHeight);
  /// The three passes over ioOut (the HDR frame, colour attachment 0), which must be inWidth x inHeight.
  void render(const SteamInput& inInput, const SteamLook& inLook, const RenderTarget& ioOut);
  /// The march's result of the last frame: scattered light and transmittance (tests).
  const RenderTarget& march() const { return m_march; }

 private:
  SteamRenderer() = default;
  void upload(const AirField& inAir);

  Program m_light, m_marchProg, m_composite;
  RenderTarget m_march;
  GLuint m_mist = 0, m_sunLight = 0, m_emptyVao = 0;
  int m_nx = 0, m_ny = 0, m_nz = 0;
};

}  // namespace sph::gl
