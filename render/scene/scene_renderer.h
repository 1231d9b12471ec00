// SceneRenderer: everything one frame of a simulation shows: the colliders (translucent walls, opaque
// spheres and planes), the particles as spheres from the ring, and a text readout. Used by the viewer,
// the headless frame writer, the tests and the benchmarks alike.
#pragma once

#include <memory>
#include <string>

#include "gl/gl_context.h"
#include "mesh/mesh_renderer.h"
#include "fluid/anisotropy.h"
#include "scene/camera.h"
#include "scene/realistic_renderer.h"
#include "scene/text_overlay.h"
#include "spheres/sphere_renderer.h"
#include "colliders/collider.h"
#include "core/parallel.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph::gl {

/// What a frame shows the fluid as: the debugging spheres or the realistic tea (screen-space fluid,
/// porcelain, shadows, tone mapping).
enum class Look : uint8_t { Spheres, Tea };

/// Per-frame drawing options.
struct ViewOptions {
  Look look = Look::Spheres;
  Quality quality;              ///< the realistic look's preset
  SphereMode mode = SphereMode::Impostor;
  ColourBy colour = ColourBy::Speed;
  bool fixedRange = false;      ///< use range instead of the frame's min/max
  glm::vec2 range{0.0f, 3.0f};
  glm::vec3 background{0.11f, 0.12f, 0.14f};
};

/// Draws simulation frames.
class SceneRenderer {
 public:
  static Result<std::unique_ptr<SceneRenderer>> create(const World& inWorld, int inIcoLevel = 2);
  ~SceneRenderer();
  /// Clears inFbo, draws colliders and particles (written from the store into the ring now) and inText.
  void render(const Context& inCtx, const OrbitCamera& inCamera, const ParticleStore& inParticles,
              float inParticleRadius, const ViewOptions& inOptions, const std::string& inText);
  /// Same, but the particles are already in a ring region (the viewer's simulation thread wrote them).
  void renderRegion(const Context& inCtx, const OrbitCamera& inCamera, const MappedRing::Region& inRegion,
                    uint32_t inCount, glm::vec2 inRange, float inParticleRadius, const ViewOptions& inOptions,
                    const std::string& inText);
  /// The tea look's ellipsoids for renderRegion's inCount particles, from their positions in the ring's
  /// order (the viewer's simulation thread hands them over with the region); they stand until the next
  /// call. A no-op unless the options draw anisotropic tea.
  void prepareEllipsoids(const float* inX, const float* inY, const float* inZ, uint32_t inCount, float inParticleRadius,
                         const ViewOptions& inOptions);
  SphereRenderer& spheres() { return *m_spheres; }
  /// Loads an STL file and draws it (opaque porcelain white) from now on; warnings go to stderr.
  Result<bool> addStl(const std::string& inPath);
  /// A camera that frames the scene's blocks and colliders.
  OrbitCamera defaultCamera() const { return m_camera; }
  /// The realistic look's renderer (created on first use), e.g. to profile its passes; null before.
  RealisticRenderer* realistic() { return m_realistic.get(); }
  /// The air whose mist the tea look draws from now on (the steam effect's, or a copy of it), or nullptr.
  void setAir(const AirField* inAir) { m_air = inAir; }
  /// Moves the drawn mesh colliders to the primitives' current poses (moving bodies); call between steps.
  void updatePoses(const std::vector<Primitive>& inPrims);

 private:
  SceneRenderer() = default;
  std::unique_ptr<SphereRenderer> m_spheres;
  std::unique_ptr<MeshRenderer> m_meshes;
  std::unique_ptr<TextOverlay> m_text;
  std::unique_ptr<RealisticRenderer> m_realistic;
  glm::vec3 m_lo{-1.0f}, m_hi{1.0f};  // the scene's bounds (shadow map)
  TeaDesc m_tea;                      // the scene's liquid optics, for the realistic look
  const AirField* m_air = nullptr;    // the steam's air, drawn by the realistic look
  Anisotropy m_anisotropy;            // the tea look's ellipsoids of render()'s particles
  GLuint m_axesBuffer = 0;
  uint32_t m_axesFor = 0;             // particle count m_axesBuffer holds (0: none)
  TaskPool m_pool{2};
  OrbitCamera m_camera;
  std::vector<std::pair<std::size_t, std::size_t>> m_posed;  // (primitive, GPU mesh) of mesh colliders
};

}  // namespace sph::gl
