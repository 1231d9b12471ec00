// ByteWriter and ByteReader: the little-endian binary layout of checkpoints (World::saveState and the
// checkpoint file). The reader never reads past its span: a short or damaged input makes every later read
// fail and leaves the target values as they were, so a caller checks ok() once at the end and reports
// where the input ran out.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

static_assert(std::endian::native == std::endian::little, "checkpoints are written in the machine's byte order");

/// Appends values to a byte vector.
class ByteWriter {
 public:
  template <class T>
  void put(const T& inValue) {
    static_assert(std::is_trivially_copyable_v<T>);
    putBytes(&inValue, sizeof(T));
  }
  void putBytes(const void* inData, std::size_t inCount) {
    // resize and memcpy rather than insert: g++ 12 inlines insert's growth path into a false
    // -Wstringop-overflow when the first value goes into an empty vector.
    if (inCount == 0) return;
    const std::size_t at = m_bytes.size();
    m_bytes.resize(at + inCount);
    std::memcpy(m_bytes.data() + at, inData, inCount);
  }
  void putString(const std::string& inText) {
    put<uint64_t>(inText.size());
    putBytes(inText.data(), inText.size());
  }
  std::vector<uint8_t>& bytes() { return m_bytes; }

 private:
  std::vector<uint8_t> m_bytes;
};

/// Reads values back from a span; after the first short read every read fails.
class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> inBytes) : m_bytes(inBytes) {}

  template <class T>
  bool get(T& outValue) {
    static_assert(std::is_trivially_copyable_v<T>);
    return getBytes(&outValue, sizeof(T));
  }
  bool getBytes(void* outData, std::size_t inCount) {
    if (inCount == 0) return m_ok;  // an empty vector's data() may be null, which memcpy must not get
    if (!m_ok || inCount > m_bytes.size() - m_pos) return m_ok = false;
    std::memcpy(outData, m_bytes.data() + m_pos, inCount);
    m_pos += inCount;
    return true;
  }
  /// A string of at most inMaxLength bytes (a longer length field is damage, not a string).
  bool getString(std::string& outText, std::size_t inMaxLength) {
    uint64_t n = 0;
    if (!get(n) || n > inMaxLength || n > m_bytes.size() - m_pos) return m_ok = false;
    outText.assign(reinterpret_cast<const char*>(m_bytes.data() + m_pos), n);
    m_pos += n;
    return true;
  }
  /// Marks the input bad (a value read in full but out of its range).
  void fail() { m_ok = false; }
  bool ok() const { return m_ok; }
  std::size_t position() const { return m_pos; }
  std::size_t remaining() const { return m_bytes.size() - m_pos; }

 private:
  std::span<const uint8_t> m_bytes;
  std::size_t m_pos = 0;
  bool m_ok = true;
};

/// FNV-1a over bytes (a checkpoint's checksum; not cryptographic).
inline uint64_t fnv1a(std::span<const uint8_t> inBytes, uint64_t inHash = 1469598103934665603ull) {
  for (uint8_t b : inBytes) inHash = (inHash ^ b) * 1099511628211ull;
  return inHash;
}

}  // namespace sph
