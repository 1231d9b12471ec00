// AlignedBuffer: an owning, 64-byte aligned array of 4-byte words (floats or uint32), the storage of
// every particle column. 64 bytes is one cache line and one AVX-512 register.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

namespace sph {

/// Alignment of every particle column, in bytes.
inline constexpr std::size_t kColumnAlign = 64;

/// Owning 64-byte aligned buffer of 32-bit words; contents are zeroed on allocation.
class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t inWords) { allocate(inWords); }
  ~AlignedBuffer() { std::free(m_data); }
  AlignedBuffer(AlignedBuffer&& ioOther) noexcept
      : m_data(std::exchange(ioOther.m_data, nullptr)), m_words(std::exchange(ioOther.m_words, 0)) {}
  AlignedBuffer& operator=(AlignedBuffer&& ioOther) noexcept {
    std::swap(m_data, ioOther.m_data);
    std::swap(m_words, ioOther.m_words);
    return *this;
  }
  AlignedBuffer(const AlignedBuffer&) = delete;
  AlignedBuffer& operator=(const AlignedBuffer&) = delete;

  /// Replaces the contents with inWords zeroed words.
  void allocate(std::size_t inWords) {
    std::free(m_data);
    m_data = nullptr;
    m_words = 0;
    if (inWords == 0) return;
    const std::size_t bytes = (inWords * 4 + kColumnAlign - 1) / kColumnAlign * kColumnAlign;
    m_data = static_cast<uint32_t*>(std::aligned_alloc(kColumnAlign, bytes));
    if (m_data == nullptr) throw std::bad_alloc();
    std::memset(m_data, 0, bytes);
    m_words = inWords;
  }

  std::size_t words() const { return m_words; }
  uint32_t* data() { return m_data; }
  const uint32_t* data() const { return m_data; }
  float* floats() { return reinterpret_cast<float*>(m_data); }
  const float* floats() const { return reinterpret_cast<const float*>(m_data); }

 private:
  uint32_t* m_data = nullptr;
  std::size_t m_words = 0;
};

}  // namespace sph
