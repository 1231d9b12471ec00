// MeshRenderer: static triangle meshes (STL models, collider shapes) uploaded once to immutable buffers
// and drawn lit, opaque or translucent.
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "gl/program.h"
#include "io/triangle_mesh.h"

namespace sph::gl {

/// One mesh on the GPU.
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei indexCount = 0;
  glm::vec4 colour{0.8f, 0.8f, 0.8f, 1.0f};
  glm::mat4 model{1.0f};
};

/// Draws GpuMeshes with one program.
class MeshRenderer {
 public:
  static Result<std::unique_ptr<MeshRenderer>> create();
  ~MeshRenderer();
  /// Uploads a mesh (positions and normals interleaved, 24 bytes per vertex).
  void add(const IndexedMesh& inMesh, glm::vec4 inColour, glm::mat4 inModel = glm::mat4(1.0f));
  /// Draws opaque meshes, then translucent ones with blending and no depth writes.
  void draw(const glm::mat4& inView, const glm::mat4& inProj) const;
  std::size_t count() const { return m_meshes.size(); }
  std::vector<GpuMesh>& meshes() { return m_meshes; }

 private:
  MeshRenderer() = default;
  Program m_program;
  std::vector<GpuMesh> m_meshes;
};

}  // namespace sph::gl
