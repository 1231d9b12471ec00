// The SIMD batch type against width 1: tail masks, selects and reductions agree lane for lane.
#include "simd/wide.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

#include <vector>

namespace sph {

template <class F>
float maskedSum(const float* inP, int inCount) {
  constexpr int W = simd::Traits<F>::kWidth;
  F acc(0.0f);
  for (int j = 0; j < inCount; j += W)
    acc += simd::select(simd::tailMask<F>(inCount - j), simd::load<F>(inP + j), F(0.0f));
  return simd::reduceAdd(acc);
}

TEST(Wide, TailMaskedSumMatchesScalarForEveryLength) {
  std::vector<float> data(64 + 16, 0.0f);
  for (int i = 0; i < 64; ++i) data[i] = float(i % 7) + 0.25f;
  for (int i = 64; i < 80; ++i) data[i] = 1e30f;  // poison past the end: the mask must exclude it
  for (int n = 0; n <= 64; ++n) {
    float expected = 0.0f;
    for (int i = 0; i < n; ++i) expected += data[i];
    EXPECT_FLOAT_EQ(maskedSum<simd::Float1>(data.data(), n), expected) << n;
    EXPECT_FLOAT_EQ(maskedSum<simd::FloatW>(data.data(), n), expected) << n;
  }
}

TEST(Wide, CountAndMaxAgree) {
  alignas(64) float v[16] = {3, -1, 8, 2, 5, 5, 9, 0, 1, 1, 1, 1, 4, 4, 4, 4};
  const simd::FloatW w = simd::load<simd::FloatW>(v);
  int expectedCount = 0;
  float expectedMax = v[0];
  for (int i = 0; i < simd::kWidthW; ++i) {
    expectedCount += v[i] > 2.0f ? 1 : 0;
    expectedMax = std::max(expectedMax, v[i]);
  }
  EXPECT_EQ(simd::countTrue(w > simd::FloatW(2.0f)), expectedCount);
  EXPECT_EQ(simd::reduceMax(w), expectedMax);
  EXPECT_STRNE(simd::isaName(), "");
  EXPECT_STREQ(simd::checkCpuSupport(), "");
}

/// Lane k of inV (through a store, so the test does not trust any lane accessor of the code under test).
template <class F>
inline float laneOf(F inV, int inK) {
  alignas(64) float lanes[16];
  simd::storeU(lanes, inV);
  return lanes[inK];
}

// The listed passes' neighbour loads: every lane must hold the value of its own index, in lane order
// (a transposition that swaps two lanes would still sum to the right total over a whole run). For the
// build's batch and for the pair list's (8 lanes in an AVX-512 build).
template <class F>
void expectLaneLoadsReadEachLanesOwnIndex() {
  constexpr int W = simd::Traits<F>::kWidth;
  const int n = 97;
  std::vector<float> value(n), xyzw(4 * n);
  for (int i = 0; i < n; ++i) {
    value[i] = 1.5f * float(i) - 20.0f;
    xyzw[4 * i] = float(i), xyzw[4 * i + 1] = 1000.0f + float(i), xyzw[4 * i + 2] = -float(i) - 0.5f;
    xyzw[4 * i + 3] = 1e30f + float(i);  // the fourth field only where asked for
  }
  // The loads take offsets 4 j (the pair list's form), not indices.
  std::vector<int32_t> index(W), offset(W);
  for (int trial = 0; trial < 50; ++trial) {
    for (int k = 0; k < W; ++k) index[k] = (trial * 31 + k * 17 + k * k * 5) % n, offset[k] = 4 * index[k];
    const F p = simd::loadLanes(value.data(), offset.data(), F{});
    F x, y, z, w;
    simd::loadXyzLanes(xyzw.data(), offset.data(), x, y, z);
    for (int k = 0; k < W; ++k) {
      const int j = index[k];
      ASSERT_EQ(laneOf(p, k), value[j]) << "lane " << k;
      ASSERT_EQ(laneOf(x, k), xyzw[4 * j]) << "lane " << k;
      ASSERT_EQ(laneOf(y, k), xyzw[4 * j + 1]) << "lane " << k;
      ASSERT_EQ(laneOf(z, k), xyzw[4 * j + 2]) << "lane " << k;
    }
    simd::loadXyzwLanes(xyzw.data(), offset.data(), x, y, z, w);
    for (int k = 0; k < W; ++k) ASSERT_EQ(laneOf(w, k), xyzw[4 * index[k] + 3]) << "lane " << k;
  }
}

TEST(Wide, LaneLoadsReadEachLanesOwnIndex) {
  expectLaneLoadsReadEachLanesOwnIndex<simd::FloatW>();
  expectLaneLoadsReadEachLanesOwnIndex<simd::FloatP>();
}

// The pair list's G_ij in 16-bit fixed point: rounded to the nearest step, saturated at +-32767, the same
// for -v as for v (so G_ji = -G_ij survives), and read back lane by lane.
TEST(Wide, FixedPointPairVectorsRoundSaturateAndStaySymmetric) {
  using P = simd::FloatP;
  constexpr int W = simd::kWidthP;
  alignas(64) float in[16];
  for (int trial = 0; trial < 20; ++trial) {
    for (int k = 0; k < W; ++k) in[k] = (trial % 2 ? -1.0f : 1.0f) * (float(k * 4099 + trial * 37) * 0.73f - 9000.0f);
    in[0] = 40000.0f + float(trial);  // beyond the range
    int16_t q[16], qn[16];
    const P v = simd::load<P>(in);
    simd::storeFixed16(q, v);
    simd::storeFixed16(qn, P(0.0f) - v);
    const P back = simd::loadFixed16(q, P{});
    for (int k = 0; k < W; ++k) {
      const float expected = std::max(-32767.0f, std::min(32767.0f, std::nearbyint(in[k])));
      ASSERT_EQ(float(q[k]), expected) << "lane " << k << " of " << in[k];
      ASSERT_EQ(int(qn[k]), -int(q[k])) << "lane " << k;
      ASSERT_EQ(laneOf(back, k), expected) << "lane " << k;
    }
    EXPECT_FLOAT_EQ(simd::reduceAdd(back), [&] {
      float sum = 0.0f;
      for (int k = 0; k < W; ++k) sum += float(q[k]);
      return sum;
    }());
  }
}

// The pair list's index store: the selected lanes' float-encoded indices, packed low, as int32.
TEST(Wide, CompressStoreIndexPacksTheSelectedLanes) {
  constexpr int W = simd::kWidthW;
  alignas(64) float indexLanes[W], selector[W];
  for (int k = 0; k < W; ++k) indexLanes[k] = float(1000 + 3 * k);
  for (int bits = 0; bits < (1 << W) && bits < 4096; bits += (W > 8 ? 37 : 1)) {
    for (int k = 0; k < W; ++k) selector[k] = (bits >> k) & 1 ? 1.0f : 0.0f;
    const auto mask = simd::load<simd::FloatW>(selector) > simd::FloatW(0.5f);
    std::vector<int32_t> out(W, -1);
    const int count = simd::compressStoreIndex(out.data(), mask, simd::load<simd::FloatW>(indexLanes));
    int expected = 0;
    for (int k = 0; k < W; ++k)
      if ((bits >> k) & 1) {
        ASSERT_LT(expected, count) << "mask " << bits;
        EXPECT_EQ(out[expected], 1000 + 3 * k) << "mask " << bits << " slot " << expected;
        ++expected;
      }
    EXPECT_EQ(count, expected) << "mask " << bits;
  }
}

}  // namespace sph
