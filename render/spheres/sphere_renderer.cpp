// Instanced sphere drawing with direct state access; see sphere_renderer.h.
#include "spheres/sphere_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <vector>

#include "sphere_impostor_frag.h"
#include "sphere_impostor_vert.h"
#include "sphere_mesh_frag.h"
#include "sphere_mesh_vert.h"
#include "spheres/icosphere.h"

namespace sph::gl {

Result<std::unique_ptr<SphereRenderer>> SphereRenderer::create(int inIcoLevel) {
  std::unique_ptr<SphereRenderer> r(new SphereRenderer());
  auto imp = Program::create("sphere_impostor", k_sphere_impostor_vert, k_sphere_impostor_frag);
  if (!imp) return imp.errors();
  auto mesh = Program::create("sphere_mesh", k_sphere_mesh_vert, k_sphere_mesh_frag);
  if (!mesh) return mesh.errors();
  r->m_impostor = std::move(imp.value());
  r->m_mesh = std::move(mesh.value());

  // Impostors: the per-instance vec4 only; the quad comes from gl_VertexID.
  r->m_vaoImpostor = createInstanceVao();

  // Icospheres: attribute 0 the unit-sphere vertex (binding 0), attribute 1 the instance (binding 1).
  const Icosphere ico = makeIcosphere(inIcoLevel);
  glCreateBuffers(1, &r->m_icoVbo);
  glNamedBufferStorage(r->m_icoVbo, GLsizeiptr(ico.positions.size() * sizeof(glm::vec3)), ico.positions.data(), 0);
  glCreateBuffers(1, &r->m_icoEbo);
  glNamedBufferStorage(r->m_icoEbo, GLsizeiptr(ico.indices.size() * 4), ico.indices.data(), 0);
  r->m_icoIndices = static_cast<GLsizei>(ico.indices.size());
  glCreateVertexArrays(1, &r->m_vaoMesh);
  glEnableVertexArrayAttrib(r->m_vaoMesh, 0);
  glVertexArrayAttribFormat(r->m_vaoMesh, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(r->m_vaoMesh, 0, 0);
  glVertexArrayVertexBuffer(r->m_vaoMesh, 0, r->m_icoVbo, 0, sizeof(glm::vec3));
  glEnableVertexArrayAttrib(r->m_vaoMesh, 1);
  glVertexArrayAttribFormat(r->m_vaoMesh, 1, 4, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(r->m_vaoMesh, 1, 1);
  glVertexArrayBindingDivisor(r->m_vaoMesh, 1, 1);
  glVertexArrayElementBuffer(r->m_vaoMesh, r->m_icoEbo);
  return r;
}

GLuint SphereRenderer::createInstanceVao() {
  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 4, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  glVertexArrayBindingDivisor(vao, 0, 1);
  return vao;
}

SphereRenderer::~SphereRenderer() {
  m_ring.reset();
  glDeleteVertexArrays(1, &m_vaoImpostor);
  glDeleteVertexArrays(1, &m_vaoMesh);
  glDeleteBuffers(1, &m_icoVbo);
  glDeleteBuffers(1, &m_icoEbo);
}

MappedRing::Region SphereRenderer::acquire(uint32_t inCount) {
  const std::size_t need = std::max<std::size_t>(inCount, 1) * sizeof(SphereInstance);
  if (!m_ring || m_ring->regionBytes() < need) {
    // Grow by half again so a slowly emitting scene does not reallocate every frame.
    glFinish();
    m_ring = std::make_unique<MappedRing>(need + need / 2);
    ++m_ringGeneration;
  }
  return m_ring->acquire();
}

glm::vec2 SphereRenderer::writeInstances(const TaskPool& inPool, const ParticleStore& inStore, ColourBy inColour,
                                         std::span<std::byte> outBytes) {
  const uint32_t n = inStore.size();
  auto* out = reinterpret_cast<SphereInstance*>(outBytes.data());
  const float *x = inStore.floats(ParticleStore::kPosX), *y = inStore.floats(ParticleStore::kPosY),
              *z = inStore.floats(ParticleStore::kPosZ), *vx = inStore.floats(ParticleStore::kVelX),
              *vy = inStore.floats(ParticleStore::kVelY), *vz = inStore.floats(ParticleStore::kVelZ),
              *rho = inStore.floats(ParticleStore::kDensity), *p = inStore.floats(ParticleStore::kPressure);
  const auto temperatureColumn = inStore.findColumn("temperature");
  const float* temperature = temperatureColumn ? inStore.floats(*temperatureColumn) : nullptr;
  constexpr uint32_t kBlock = 16384;
  std::vector<glm::vec2> ranges(TaskPool::blockCount(n, kBlock), glm::vec2(1e30f, -1e30f));
  inPool.parallelFor(n, kBlock, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    glm::vec2 r(1e30f, -1e30f);
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      float v = 0.0f;
      switch (inColour) {
        case ColourBy::Speed: v = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]); break;
        case ColourBy::Density: v = rho[i]; break;
        case ColourBy::Pressure: v = p[i]; break;
        case ColourBy::Temperature: v = temperature ? temperature[i] : 0.0f; break;
      }
      out[i] = {x[i], y[i], z[i], v};
      r.x = std::min(r.x, v);
      r.y = std::max(r.y, v);
    }
    ranges[inBlock] = r;
  });
  glm::vec2 all(1e30f, -1e30f);
  for (const glm::vec2& r : ranges) all = {std::min(all.x, r.x), std::max(all.y, r.y)};
  if (n == 0) all = {0.0f, 1.0f};
  return all;
}

void SphereRenderer::draw(const SphereFrame& inFrame, const MappedRing::Region& inRegion, uint32_t inCount) {
  const bool impostor = inFrame.mode == SphereMode::Impostor;
  const GLuint prog = impostor ? m_impostor.id() : m_mesh.id();
  glUseProgram(prog);
  glProgramUniformMatrix4fv(prog, 0, 1, GL_FALSE, glm::value_ptr(inFrame.view));
  glProgramUniformMatrix4fv(prog, 1, 1, GL_FALSE, glm::value_ptr(inFrame.proj));
  glProgramUniform1f(prog, 2, inFrame.radius);
  glProgramUniform2f(prog, 3, inFrame.range.x, inFrame.range.y);
  if (inCount > 0) {
    if (impostor) {
      glVertexArrayVertexBuffer(m_vaoImpostor, 0, m_ring->buffer(), GLintptr(inRegion.offset), sizeof(SphereInstance));
      glBindVertexArray(m_vaoImpostor);
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(inCount));
    } else {
      glVertexArrayVertexBuffer(m_vaoMesh, 1, m_ring->buffer(), GLintptr(inRegion.offset), sizeof(SphereInstance));
      glBindVertexArray(m_vaoMesh);
      glDrawElementsInstanced(GL_TRIANGLES, m_icoIndices, GL_UNSIGNED_INT, nullptr, GLsizei(inCount));
    }
  }
  m_ring->release(inRegion);
}

}  // namespace sph::gl
