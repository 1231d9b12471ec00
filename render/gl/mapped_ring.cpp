// Persistent mapping with fences; see mapped_ring.h.
#include "gl/mapped_ring.h"

#include <stdexcept>

namespace sph::gl {

MappedRing::MappedRing(std::size_t inRegionBytes, int inRegions)
    : m_regionBytes((inRegionBytes + 255) / 256 * 256), m_fences(std::max(inRegions, 1), nullptr) {
  const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  const std::size_t total = m_regionBytes * m_fences.size();
  glCreateBuffers(1, &m_buffer);
  // The storage flags must include the map flags for a persistent map to be legal.
  glNamedBufferStorage(m_buffer, static_cast<GLsizeiptr>(total), nullptr, flags);
  m_mapped = static_cast<std::byte*>(glMapNamedBufferRange(m_buffer, 0, static_cast<GLsizeiptr>(total), flags));
  if (m_mapped == nullptr) throw std::runtime_error("MappedRing: glMapNamedBufferRange failed");
}

MappedRing::~MappedRing() {
  for (GLsync f : m_fences)
    if (f != nullptr) glDeleteSync(f);
  if (m_buffer != 0) {
    glUnmapNamedBuffer(m_buffer);
    glDeleteBuffers(1, &m_buffer);
  }
}

bool MappedRing::isFree(int inRegion) const {
  GLsync f = m_fences[inRegion];
  if (f == nullptr) return true;
  GLint status = GL_UNSIGNALED;
  glGetSynciv(f, GL_SYNC_STATUS, 1, nullptr, &status);
  return status == GL_SIGNALED;
}

MappedRing::Region MappedRing::acquire() {
  const int k = m_next;
  m_next = (m_next + 1) % regions();
  if (GLsync f = m_fences[k]; f != nullptr) {
    // First poll without waiting; then wait with a flush, 1 ms at a time, until the GPU is done.
    GLenum r = glClientWaitSync(f, 0, 0);
    if (r == GL_TIMEOUT_EXPIRED) {
      ++m_waits;
      do {
        r = glClientWaitSync(f, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000);
      } while (r == GL_TIMEOUT_EXPIRED);
    }
    // The invariant the tests check: at hand-out the fence has signalled.
    GLint status = GL_UNSIGNALED;
    glGetSynciv(f, GL_SYNC_STATUS, 1, nullptr, &status);
    if (status != GL_SIGNALED) ++m_unsignalled;
    glDeleteSync(f);
    m_fences[k] = nullptr;
  }
  return Region{std::span<std::byte>(m_mapped + m_regionBytes * k, m_regionBytes), m_regionBytes * k, k};
}

void MappedRing::release(const Region& inRegion) {
  if (m_fences[inRegion.index] != nullptr) glDeleteSync(m_fences[inRegion.index]);
  m_fences[inRegion.index] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

}  // namespace sph::gl
