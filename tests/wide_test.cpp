// The SIMD batch type against width 1: tail masks, selects and reductions agree lane for lane.
#include "simd/wide.h"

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
inline float laneOf(simd::FloatW inV, int inK) {
  alignas(64) float lanes[simd::kWidthW];
  simd::storeU(lanes, inV);
  return lanes[inK];
}

// The listed passes' neighbour loads: every lane must hold the value of its own index, in lane order
// (a transposition that swaps two lanes would still sum to the right total over a whole run).
TEST(Wide, LaneLoadsReadEachLanesOwnIndex) {
  constexpr int W = simd::kWidthW;
  const int n = 97;
  std::vector<float> value(n), xyzw(4 * n);
  for (int i = 0; i < n; ++i) {
    value[i] = 1.5f * float(i) - 20.0f;
    xyzw[4 * i] = float(i), xyzw[4 * i + 1] = 1000.0f + float(i), xyzw[4 * i + 2] = -float(i) - 0.5f;
    xyzw[4 * i + 3] = 1e30f;  // the unused slot must not leak into x, y or z
  }
  std::vector<int32_t> index(W);
  for (int trial = 0; trial < 50; ++trial) {
    for (int k = 0; k < W; ++k) index[k] = (trial * 31 + k * 17 + k * k * 5) % n;
    const simd::FloatW p = simd::loadLanes(value.data(), index.data(), simd::FloatW{});
    simd::FloatW x, y, z;
    simd::loadXyzLanes(xyzw.data(), index.data(), x, y, z);
    for (int k = 0; k < W; ++k) {
      const int j = index[k];
      ASSERT_EQ(laneOf(p, k), value[j]) << "lane " << k;
      ASSERT_EQ(laneOf(x, k), xyzw[4 * j]) << "lane " << k;
      ASSERT_EQ(laneOf(y, k), xyzw[4 * j + 1]) << "lane " << k;
      ASSERT_EQ(laneOf(z, k), xyzw[4 * j + 2]) << "lane " << k;
    }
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
