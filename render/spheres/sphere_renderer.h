// SphereRenderer: particles as lit spheres, instanced, fed by the MappedRing. Two modes: ray-cast
// impostors on camera-facing quads (correct depth, 4 vertices per particle: the choice for large counts)
// and triangulated icospheres (a chosen subdivision level).
//
// Per particle the ring holds 16 bytes: x, y, z and one colour value (speed, density or pressure),
// written straight from the solver's columns in parallel blocks: no intermediate copy, no allocation.
#pragma once

#include <memory>

#include <glm/glm.hpp>

#include "core/parallel.h"
#include "sph/result.h"
#include "gl/mapped_ring.h"
#include "gl/program.h"
#include "particles/particle_store.h"

namespace sph::gl {

enum class SphereMode : uint8_t { Impostor, Icosphere };
/// What the sphere view colours by; Temperature reads the heat effect's column (0 without heat).
enum class ColourBy : uint8_t { Speed, Density, Pressure, Temperature };
inline constexpr int kColourByCount = 4;

/// One particle instance in the ring (16 bytes).
struct SphereInstance {
  float x, y, z, value;
};
static_assert(sizeof(SphereInstance) == 16);

/// What a frame draws.
struct SphereFrame {
  glm::mat4 view, proj;
  float radius = 0.01f;
  glm::vec2 range{0.0f, 1.0f};  ///< colour value mapped to the ramp's ends
  SphereMode mode = SphereMode::Impostor;
};

/// Instanced sphere drawing from a ring of persistently mapped regions.
class SphereRenderer {
 public:
  static Result<std::unique_ptr<SphereRenderer>> create(int inIcoLevel);
  ~SphereRenderer();

  /// Acquires a ring region big enough for inCount particles (grows the ring if needed).
  MappedRing::Region acquire(uint32_t inCount);
  /// Writes the store's particles into the region; returns the colour value's min and max.
  static glm::vec2 writeInstances(const TaskPool& inPool, const ParticleStore& inStore, ColourBy inColour,
                                  std::span<std::byte> outBytes);
  /// Draws inCount instances from the region, then fences it.
  void draw(const SphereFrame& inFrame, const MappedRing::Region& inRegion, uint32_t inCount);
  MappedRing& ring() { return *m_ring; }
  /// A vertex array whose attribute 0 is one SphereInstance per instance from binding 0 (the quad or the
  /// sphere comes from elsewhere); the caller binds the ring region and owns the array.
  static GLuint createInstanceVao();
  /// Counts ring (re)creations: regions acquired before a change are gone.
  std::size_t ringGeneration() const { return m_ringGeneration; }

 private:
  SphereRenderer() = default;
  Program m_impostor, m_mesh;
  GLuint m_vaoImpostor = 0, m_vaoMesh = 0, m_icoVbo = 0, m_icoEbo = 0;
  GLsizei m_icoIndices = 0;
  std::unique_ptr<MappedRing> m_ring;
  std::size_t m_ringGeneration = 0;
};

}  // namespace sph::gl
