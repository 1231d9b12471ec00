// The SIMD batch types every pass is written against, and the ~15 operations the passes need.
//
//   Float1 / Mask1  width 1, plain float and bool: the scalar fallback and the tests' reference.
//   FloatX / MaskX  xsimd::batch<float> for the instruction set the build chose (CMake SPH_SIMD);
//                   absent in an SPH_SIMD=scalar build.
//   FloatW / MaskW  the build's choice: FloatX when available, else Float1.
//   FloatP          the pair list's batch: FloatW, or 8 lanes (FloatH) in an AVX-512 build.
//
// A pass is a template over F (Float1 or FloatX), so the scalar path is the same code at width 1 and a
// test can compare both widths in one binary. The passes see only these types and functions; the
// arithmetic is xsimd's. A few operations are raw AVX2 / AVX-512 intrinsics, all in this file, because
// xsimd has no form of them that is as fast: the horizontal sum (xsimd's crossed 128-bit lanes with
// vpermf128), the compressed store of the candidates that pass the distance test (vcompressps, or a
// permute from a lookup table at 8 lanes), the 16-bit fixed-point loads and stores of the pair list, and
// the lane-by-lane loads of neighbour values by offset (the hardware gather is slower; see loadLanes).
// Each has a plain C++ branch for other instruction sets, checked against it by tests/wide_test.cpp.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#if !defined(SPH_SIMD_SCALAR)
#include <xsimd/xsimd.hpp>
#endif

// GCC 12's AVX-512 intrinsics pass an undefined vector as the masked builtins' pass-through
// (_mm512_extractf64x4_pd, _mm512_cvttps_epi32), which it then reports as used uninitialized wherever
// they are inlined: a false positive (fixed in GCC 13), silenced for the intrinsics of this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

namespace sph::simd {

/// One-lane mask: the width-1 counterpart of xsimd::batch_bool.
struct Mask1 {
  bool v;
  friend Mask1 operator&(Mask1 a, Mask1 b) { return {a.v && b.v}; }
  friend Mask1 operator|(Mask1 a, Mask1 b) { return {a.v || b.v}; }
  friend Mask1 operator!(Mask1 a) { return {!a.v}; }
};

/// One-lane float with the same operators as xsimd::batch<float>.
struct Float1 {
  float v;
  Float1() = default;
  Float1(float inV) : v(inV) {}  // NOLINT: implicit broadcast, as xsimd's batch(float)
  friend Float1 operator+(Float1 a, Float1 b) { return {a.v + b.v}; }
  friend Float1 operator-(Float1 a, Float1 b) { return {a.v - b.v}; }
  friend Float1 operator*(Float1 a, Float1 b) { return {a.v * b.v}; }
  friend Float1 operator/(Float1 a, Float1 b) { return {a.v / b.v}; }
  friend Float1 operator-(Float1 a) { return {-a.v}; }
  Float1& operator+=(Float1 b) { v += b.v; return *this; }
  Float1& operator-=(Float1 b) { v -= b.v; return *this; }
  friend Mask1 operator<(Float1 a, Float1 b) { return {a.v < b.v}; }
  friend Mask1 operator<=(Float1 a, Float1 b) { return {a.v <= b.v}; }
  friend Mask1 operator>(Float1 a, Float1 b) { return {a.v > b.v}; }
  friend Mask1 operator>=(Float1 a, Float1 b) { return {a.v >= b.v}; }
};

/// Lane count and mask type of a batch type.
template <class F>
struct Traits;

template <>
struct Traits<Float1> {
  static constexpr int kWidth = 1;
  using Mask = Mask1;
  static constexpr const char* kName = "scalar";
};

inline Float1 loadU(const float* inP, Float1) { return {*inP}; }
inline void storeU(float* outP, Float1 inV) { *outP = inV.v; }
inline Float1 select(Mask1 inM, Float1 inA, Float1 inB) { return inM.v ? inA : inB; }
inline float reduceAdd(Float1 inV) { return inV.v; }
inline float reduceMax(Float1 inV) { return inV.v; }
inline float lane0(Float1 inV) { return inV.v; }
inline Float1 sqrt(Float1 inV) { return {std::sqrt(inV.v)}; }
/// a * b + c with one rounding (the same at every width, so width 1 still matches width W).
inline Float1 fma(Float1 inA, Float1 inB, Float1 inC) { return {std::fma(inA.v, inB.v, inC.v)}; }
inline Float1 max(Float1 inA, Float1 inB) { return {inA.v > inB.v ? inA.v : inB.v}; }
inline Float1 min(Float1 inA, Float1 inB) { return {inA.v < inB.v ? inA.v : inB.v}; }
inline bool any(Mask1 inM) { return inM.v; }
inline int countTrue(Mask1 inM) { return inM.v ? 1 : 0; }
/// Lanes [0, inCount) set: the tail mask of a run (inCount >= width means all lanes).
inline Mask1 firstLanes(int inCount, Float1) { return {inCount > 0}; }
/// Writes the lanes of v selected by m contiguously from outP (which must have room for W floats: the
/// unselected tail is garbage) and returns how many were selected.
inline int compressStore(float* outP, Mask1 inM, Float1 inV) {
  *outP = inV.v;
  return inM.v ? 1 : 0;
}

/// compressStore for a float-encoded index (exact below 2^24), written as int32.
inline int compressStoreIndex(int32_t* outP, Mask1 inM, Float1 inIndex) {
  *outP = static_cast<int32_t>(inIndex.v);
  return inM.v ? 1 : 0;
}
// The lane loads take offsets, not indices: inOffset[k] = 4 j for element j, which is at once the byte
// offset of float j and the float offset of 16-byte record j. Either address is then base + offset at
// scale 1 or 4, with no shift per lane (the pair list stores 4 j).
namespace detail {
inline const float* atByte(const float* inBase, int32_t inOffset) {
  return reinterpret_cast<const float*>(reinterpret_cast<const char*>(inBase) + std::size_t(uint32_t(inOffset)));
}
inline const float* atRecord(const float* inXyzw, int32_t inOffset) { return inXyzw + std::size_t(uint32_t(inOffset)); }
}  // namespace detail
/// inBase[j] for the W offsets 4 j at inOffset (lane k from inOffset[k]).
inline Float1 loadLanes(const float* inBase, const int32_t* inOffset, Float1) { return {*detail::atByte(inBase, inOffset[0])}; }
/// The x, y, z of the W 16-byte records (x, y, z, unused) j at inOffset[k] = 4 j.
inline void loadXyzLanes(const float* inXyzw, const int32_t* inOffset, Float1& outX, Float1& outY, Float1& outZ) {
  const float* p = detail::atRecord(inXyzw, inOffset[0]);
  outX = p[0], outY = p[1], outZ = p[2];
}
/// All four fields of the W records j at inOffset[k] = 4 j.
inline void loadXyzwLanes(const float* inXyzw, const int32_t* inOffset, Float1& outX, Float1& outY, Float1& outZ,
                          Float1& outW) {
  const float* p = detail::atRecord(inXyzw, inOffset[0]);
  outX = p[0], outY = p[1], outZ = p[2], outW = p[3];
}

/// 16-bit fixed point (the pair list's G_ij): the value in units of its step, rounded to nearest and
/// saturated at +-32767; loading gives the units back as floats (the caller multiplies by the step).
inline Float1 loadFixed16(const int16_t* inP, Float1) { return {static_cast<float>(*inP)}; }
inline void storeFixed16(int16_t* outP, Float1 inV) {
  const float c = inV.v > 32767.0f ? 32767.0f : (inV.v < -32767.0f ? -32767.0f : inV.v);
  *outP = static_cast<int16_t>(std::lrint(c));
}

#if !defined(SPH_SIMD_SCALAR)
using FloatX = xsimd::batch<float>;
using MaskX = FloatX::batch_bool_type;

#if defined(__AVX2__)
// Eight-lane forms of the operations below, shared by FloatX in an AVX2 build and by FloatH (the pair
// list's batch) in an AVX-512 build.
namespace detail8 {
inline float reduceAdd(__m256 inV) {
  const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(inV), _mm256_extractf128_ps(inV, 1));
  const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_movehdup_ps(s2)));
}
inline __m256 loadLanes(const float* inBase, const int32_t* q) {
  const auto at = [&](int inK) { return *detail::atByte(inBase, q[inK]); };
  return _mm256_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7));
}
inline void loadXyzwLanes(const float* inXyzw, const int32_t* inOffset, __m256& outX, __m256& outY, __m256& outZ,
                          __m256& outW) {
  const auto rec = [&](int inK) { return _mm_loadu_ps(detail::atRecord(inXyzw, inOffset[inK])); };
  const auto row = [&](int inK) { return _mm256_insertf128_ps(_mm256_castps128_ps256(rec(inK)), rec(inK + 4), 1); };
  const __m256 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
  const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
  outX = _mm256_shuffle_ps(t0, t2, 0x44);
  outY = _mm256_shuffle_ps(t0, t2, 0xEE);
  outZ = _mm256_shuffle_ps(t1, t3, 0x44);
  outW = _mm256_shuffle_ps(t1, t3, 0xEE);
}
inline __m256 loadFixed16(const int16_t* inP) {
  return _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(inP))));
}
/// inV already clamped to +-32 767.
inline void storeFixed16(int16_t* outP, __m256 inV) {
  const __m256i q = _mm256_cvtps_epi32(inV);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(outP), _mm_packs_epi32(_mm256_castsi256_si128(q), _mm256_extracti128_si256(q, 1)));
}
}  // namespace detail8
#endif

template <>
struct Traits<FloatX> {
  static constexpr int kWidth = static_cast<int>(FloatX::size);
  using Mask = MaskX;
  static constexpr const char* kName = xsimd::default_arch::name();
};

/// 0, 1, 2, ... per lane, for tail masks (read-only table, not state).
alignas(64) inline constexpr float kLaneIndex[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
static_assert(Traits<FloatX>::kWidth <= 16, "kLaneIndex covers up to 16 lanes");

inline FloatX loadU(const float* inP, FloatX) { return FloatX::load_unaligned(inP); }
inline void storeU(float* outP, FloatX inV) { inV.store_unaligned(outP); }
inline FloatX select(MaskX inM, FloatX inA, FloatX inB) { return xsimd::select(inM, inA, inB); }
/// The sum of the lanes by halving adds (xsimd's hadd ends in two vhaddps, three uops each on AMD, and
/// crosses 128-bit lanes with vpermf128: a listed pass's three per-particle sums spent a third of its time
/// there, measured).
inline float reduceAdd(FloatX inV) {
#if defined(__AVX512F__)
  const __m512 v = inV;
  return detail8::reduceAdd(_mm256_add_ps(_mm512_castps512_ps256(v), _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1))));
#elif defined(__AVX2__)
  return detail8::reduceAdd(inV);
#else
  return xsimd::hadd(inV);
#endif
}
inline float reduceMax(FloatX inV) {
  alignas(64) float lanes[Traits<FloatX>::kWidth];
  inV.store_aligned(lanes);
  float m = lanes[0];
  for (int i = 1; i < Traits<FloatX>::kWidth; ++i) m = lanes[i] > m ? lanes[i] : m;
  return m;
}
inline FloatX sqrt(FloatX inV) { return xsimd::sqrt(inV); }
inline FloatX fma(FloatX inA, FloatX inB, FloatX inC) { return xsimd::fma(inA, inB, inC); }
inline FloatX max(FloatX inA, FloatX inB) { return xsimd::max(inA, inB); }
inline FloatX min(FloatX inA, FloatX inB) { return xsimd::min(inA, inB); }
inline bool any(MaskX inM) { return xsimd::any(inM); }
inline int countTrue(MaskX inM) { return static_cast<int>(xsimd::hadd(xsimd::select(inM, FloatX(1.0f), FloatX(0.0f)))); }
inline MaskX firstLanes(int inCount, FloatX) {
  return FloatX::load_aligned(kLaneIndex) < FloatX(static_cast<float>(inCount));
}

#if !defined(__AVX512F__) && defined(__AVX2__)
/// For each 8-bit mask, the indices of its set lanes packed low (one byte each): AVX2 compress by permute.
inline constexpr auto kCompressLut8 = [] {
  struct Table {
    uint64_t v[256];
  } t{};
  for (int m = 0; m < 256; ++m) {
    uint64_t packed = 0;
    int k = 0;
    for (int lane = 0; lane < 8; ++lane)
      if (m & (1 << lane)) packed |= uint64_t(lane) << (8 * k++);
    t.v[m] = packed;
  }
  return t;
}();
#endif

inline int compressStore(float* outP, MaskX inM, FloatX inV) {
#if defined(__AVX512F__)
  // Compress in a register, then a plain store: Zen 4 microcodes the memory form of vcompressps.
  const __mmask16 k = inM;
  _mm512_storeu_ps(outP, _mm512_maskz_compress_ps(k, inV));
  return __builtin_popcount(k);
#elif defined(__AVX2__)
  const int bits = _mm256_movemask_ps(inM);
  const __m256i idx = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(kCompressLut8.v[bits])));
  _mm256_storeu_ps(outP, _mm256_permutevar8x32_ps(inV, idx));
  return __builtin_popcount(bits);
#else
  alignas(64) float lanes[Traits<FloatX>::kWidth];
  alignas(64) float keep[Traits<FloatX>::kWidth];
  inV.store_aligned(lanes);
  select(inM, FloatX(1.0f), FloatX(0.0f)).store_aligned(keep);
  int n = 0;
  for (int i = 0; i < Traits<FloatX>::kWidth; ++i)
    if (keep[i] != 0.0f) outP[n++] = lanes[i];
  return n;
#endif
}

/// compressStore for a float-encoded index (exact below 2^24), written as int32.
inline int compressStoreIndex(int32_t* outP, MaskX inM, FloatX inIndex) {
#if defined(__AVX512F__)
  const __mmask16 k = inM;
  _mm512_storeu_si512(outP, _mm512_maskz_compress_epi32(k, _mm512_cvttps_epi32(inIndex)));
  return __builtin_popcount(k);
#elif defined(__AVX2__)
  const int bits = _mm256_movemask_ps(inM);
  const __m256i idx = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(kCompressLut8.v[bits])));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(outP), _mm256_permutevar8x32_epi32(_mm256_cvttps_epi32(inIndex), idx));
  return __builtin_popcount(bits);
#else
  alignas(64) float packed[Traits<FloatX>::kWidth];
  const int n = compressStore(packed, inM, inIndex);
  for (int i = 0; i < n; ++i) outP[i] = static_cast<int32_t>(packed[i]);
  return n;
#endif
}

// The two loads of a listed pass's neighbour values. Zen 3's hardware gather of 8 floats costs as much
// as 8 scalar loads plus their inserts twice over (measured: a 40-pair sum of one value took 32 ns per
// particle by vgatherdps, 16 ns by scalar loads; of three values 58 ns by three gathers, 21 ns by one
// 16-byte load per neighbour and a transpose), so both load lane by lane from int32 offsets.

/// inBase[j] for the W offsets 4 j at inOffset (lane k from inOffset[k]).
inline FloatX loadLanes(const float* inBase, const int32_t* inOffset, FloatX) {
  const int32_t* q = inOffset;
#if defined(__AVX512F__)
  const auto at = [&](int inK) { return *detail::atByte(inBase, q[inK]); };
  return _mm512_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7), at(8), at(9), at(10), at(11), at(12),
                        at(13), at(14), at(15));
#elif defined(__AVX2__)
  return detail8::loadLanes(inBase, q);
#else
  alignas(64) float lanes[Traits<FloatX>::kWidth];
  for (int k = 0; k < Traits<FloatX>::kWidth; ++k) lanes[k] = *detail::atByte(inBase, q[k]);
  return FloatX::load_aligned(lanes);
#endif
}

/// The four fields of the W 16-byte records j at inOffset[k] = 4 j: one
/// 16-byte load per lane, records k, k+4, k+8, k+12 in the 128-bit parts of register k, then the 4 x 4
/// transpose of each 128-bit part (x0 x1 x2 x3 | x4 ... in lane order).
inline void loadXyzwLanes(const float* inXyzw, const int32_t* inOffset, FloatX& outX, FloatX& outY, FloatX& outZ,
                          FloatX& outW) {
#if defined(__AVX512F__)
  const auto rec = [&](int inK) { return _mm_loadu_ps(detail::atRecord(inXyzw, inOffset[inK])); };
  const auto row = [&](int inK) {
    __m512 r = _mm512_castps128_ps512(rec(inK));
    r = _mm512_insertf32x4(r, rec(inK + 4), 1);
    r = _mm512_insertf32x4(r, rec(inK + 8), 2);
    return _mm512_insertf32x4(r, rec(inK + 12), 3);
  };
  const __m512 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  const __m512 t0 = _mm512_unpacklo_ps(r0, r1), t1 = _mm512_unpackhi_ps(r0, r1);
  const __m512 t2 = _mm512_unpacklo_ps(r2, r3), t3 = _mm512_unpackhi_ps(r2, r3);
  outX = _mm512_shuffle_ps(t0, t2, 0x44);
  outY = _mm512_shuffle_ps(t0, t2, 0xEE);
  outZ = _mm512_shuffle_ps(t1, t3, 0x44);
  outW = _mm512_shuffle_ps(t1, t3, 0xEE);
#elif defined(__AVX2__)
  __m256 x, y, z, w;
  detail8::loadXyzwLanes(inXyzw, inOffset, x, y, z, w);
  outX = x, outY = y, outZ = z, outW = w;
#else
  alignas(64) float x[Traits<FloatX>::kWidth], y[Traits<FloatX>::kWidth], z[Traits<FloatX>::kWidth], w[Traits<FloatX>::kWidth];
  for (int k = 0; k < Traits<FloatX>::kWidth; ++k) {
    const float* p = detail::atRecord(inXyzw, inOffset[k]);
    x[k] = p[0], y[k] = p[1], z[k] = p[2], w[k] = p[3];
  }
  outX = FloatX::load_aligned(x), outY = FloatX::load_aligned(y), outZ = FloatX::load_aligned(z);
  outW = FloatX::load_aligned(w);
#endif
}

inline FloatX loadFixed16(const int16_t* inP, FloatX) {
#if defined(__AVX512F__)
  return _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(inP))));
#elif defined(__AVX2__)
  return detail8::loadFixed16(inP);
#else
  alignas(64) float lanes[Traits<FloatX>::kWidth];
  for (int k = 0; k < Traits<FloatX>::kWidth; ++k) lanes[k] = static_cast<float>(inP[k]);
  return FloatX::load_aligned(lanes);
#endif
}
inline void storeFixed16(int16_t* outP, FloatX inV) {
  const FloatX c = xsimd::min(xsimd::max(inV, FloatX(-32767.0f)), FloatX(32767.0f));
#if defined(__AVX512F__)
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(outP), _mm512_cvtepi32_epi16(_mm512_cvtps_epi32(c)));
#elif defined(__AVX2__)
  detail8::storeFixed16(outP, c);
#else
  alignas(64) float lanes[Traits<FloatX>::kWidth];
  c.store_aligned(lanes);
  for (int k = 0; k < Traits<FloatX>::kWidth; ++k) outP[k] = static_cast<int16_t>(std::lrint(lanes[k]));
#endif
}

/// The x, y, z of the W records (the fourth field unused: the compiler drops its shuffle).
inline void loadXyzLanes(const float* inXyzw, const int32_t* inOffset, FloatX& outX, FloatX& outY, FloatX& outZ) {
  FloatX unused;
  loadXyzwLanes(inXyzw, inOffset, outX, outY, outZ, unused);
}

using FloatW = FloatX;

#if defined(__AVX512F__)
// FloatH: eight lanes in an AVX-512 build, for the pair list. Each particle's pairs are padded to whole
// batches, ~half a batch per particle on average: at 16 lanes a 33-pair run takes 48, at 8 lanes 40
// (the listed passes ran faster in an AVX2 build than at 16 lanes: PROFILING.md, rejected alternatives).
using FloatH = xsimd::batch<float, xsimd::avx2>;
using MaskH = FloatH::batch_bool_type;
template <>
struct Traits<FloatH> {
  static constexpr int kWidth = static_cast<int>(FloatH::size);
  using Mask = MaskH;
  static constexpr const char* kName = "avx2";
};
inline FloatH loadU(const float* inP, FloatH) { return FloatH::load_unaligned(inP); }
inline void storeU(float* outP, FloatH inV) { inV.store_unaligned(outP); }
inline FloatH select(MaskH inM, FloatH inA, FloatH inB) { return xsimd::select(inM, inA, inB); }
inline float reduceAdd(FloatH inV) { return detail8::reduceAdd(inV); }
inline FloatH sqrt(FloatH inV) { return xsimd::sqrt(inV); }
inline FloatH fma(FloatH inA, FloatH inB, FloatH inC) { return xsimd::fma(inA, inB, inC); }
inline FloatH max(FloatH inA, FloatH inB) { return xsimd::max(inA, inB); }
inline FloatH min(FloatH inA, FloatH inB) { return xsimd::min(inA, inB); }
inline FloatH loadLanes(const float* inBase, const int32_t* inOffset, FloatH) { return detail8::loadLanes(inBase, inOffset); }
inline void loadXyzwLanes(const float* inXyzw, const int32_t* inOffset, FloatH& outX, FloatH& outY, FloatH& outZ,
                          FloatH& outW) {
  __m256 x, y, z, w;
  detail8::loadXyzwLanes(inXyzw, inOffset, x, y, z, w);
  outX = x, outY = y, outZ = z, outW = w;
}
inline void loadXyzLanes(const float* inXyzw, const int32_t* inOffset, FloatH& outX, FloatH& outY, FloatH& outZ) {
  FloatH unused;
  loadXyzwLanes(inXyzw, inOffset, outX, outY, outZ, unused);
}
inline FloatH loadFixed16(const int16_t* inP, FloatH) { return detail8::loadFixed16(inP); }
inline void storeFixed16(int16_t* outP, FloatH inV) {
  detail8::storeFixed16(outP, xsimd::min(xsimd::max(inV, FloatH(-32767.0f)), FloatH(32767.0f)));
}
using FloatP = FloatH;
#else
using FloatP = FloatX;
#endif
#else
using FloatW = Float1;
using FloatP = Float1;
#endif

using MaskW = Traits<FloatW>::Mask;
/// Lanes of the build's batch type.
inline constexpr int kWidthW = Traits<FloatW>::kWidth;
/// The pair list's batch type and lane count: its runs are padded to whole batches of FloatP.
inline constexpr int kWidthP = Traits<FloatP>::kWidth;

/// Loads W floats starting at inP (unaligned), as type F.
template <class F>
inline F load(const float* inP) {
  return loadU(inP, F{});
}

/// Mask with lanes [0, inCount) set, as the mask type of F.
template <class F>
inline typename Traits<F>::Mask tailMask(int inCount) {
  return firstLanes(inCount, F{});
}

/// The instruction set this binary was built for (e.g. "avx512bw", "avx2", "scalar").
const char* isaName();
/// Empty when this CPU can run the build's instruction set, else a message naming the CMake fix.
const char* checkCpuSupport();

}  // namespace sph::simd

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
