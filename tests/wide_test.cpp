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

}  // namespace sph
