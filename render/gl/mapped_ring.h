// MappedRing: one persistently mapped, coherent buffer split into N regions (3 by default), each guarded
// by a fence. The CPU writes region k while the GPU may still read k-1 and k-2; acquire() waits for the
// region's fence (set by release() after the draw that read it), so it never hands out memory the GPU is
// still reading. The buffer is mapped once, unmapped before deletion, and viewed as a std::span.
//
//   buffer  [ region 0 | region 1 | region 2 ]     fence[k] signalled => region k free
//   frame   acquire k -> write -> draw from offset(k) -> release k (fence) -> k = (k + 1) % N
#pragma once

#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sph::gl {

/// A ring of persistently mapped buffer regions.
class MappedRing {
 public:
  /// One region handed to the CPU.
  struct Region {
    std::span<std::byte> bytes;
    std::size_t offset = 0;  ///< byte offset of the region in buffer()
    int index = -1;
  };

  MappedRing(std::size_t inRegionBytes, int inRegions = 3);
  ~MappedRing();
  MappedRing(const MappedRing&) = delete;
  MappedRing& operator=(const MappedRing&) = delete;

  /// The next region, after waiting for the GPU to finish with it.
  Region acquire();
  /// Marks the region as in use by the GL commands submitted so far (call after the draw).
  void release(const Region& inRegion);

  GLuint buffer() const { return m_buffer; }
  std::size_t regionBytes() const { return m_regionBytes; }
  int regions() const { return static_cast<int>(m_fences.size()); }
  /// How many acquire() calls found the fence unsignalled and had to wait.
  uint64_t waits() const { return m_waits; }
  /// Whether region k is free now (no fence, or its fence has signalled). Test hook; does not wait.
  bool isFree(int inRegion) const;
  /// Regions handed out whose fence was checked and found unsignalled at hand-out (must stay 0).
  uint64_t unsignalledHandouts() const { return m_unsignalled; }

 private:
  GLuint m_buffer = 0;
  std::byte* m_mapped = nullptr;
  std::size_t m_regionBytes = 0;
  std::vector<GLsync> m_fences;
  int m_next = 0;
  uint64_t m_waits = 0;
  uint64_t m_unsignalled = 0;
};

}  // namespace sph::gl
