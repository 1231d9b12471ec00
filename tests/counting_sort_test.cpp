// countingSortByKey: sorted, stable, a true permutation, and identical on 1 and 2 threads.
#include "grid/counting_sort.h"

#include <gtest/gtest.h>

#include <random>

#include "core/parallel.h"

namespace sph {

static std::vector<uint32_t> sortWith(int inThreads, std::vector<uint32_t> ioKeys, uint32_t inBits,
                                      std::vector<uint32_t>& outSortedKeys) {
  TaskPool pool(inThreads);
  CountingSortScratch scratch;
  std::vector<uint32_t> perm;
  countingSortByKey(pool, ioKeys, inBits, perm, scratch);
  outSortedKeys = ioKeys;
  return perm;
}

TEST(CountingSort, SortedStablePermutationAcrossKeyWidths) {
  for (uint32_t bits : {1u, 7u, 11u, 12u, 20u, 23u}) {
    std::mt19937 rng(bits);
    const uint32_t n = 200000;
    std::vector<uint32_t> keys(n);
    // Few distinct keys (heavy ties) for small widths, many for large.
    for (auto& k : keys) k = rng() & ((1u << bits) - 1u);
    std::vector<uint32_t> sorted;
    const std::vector<uint32_t> perm = sortWith(2, keys, bits, sorted);
    ASSERT_EQ(perm.size(), n);
    std::vector<uint8_t> seen(n, 0);
    for (uint32_t i = 0; i < n; ++i) {
      ASSERT_LT(perm[i], n);
      ASSERT_FALSE(seen[perm[i]]) << "index appears twice";
      seen[perm[i]] = 1;
      ASSERT_EQ(sorted[i], keys[perm[i]]);
      if (i > 0) {
        ASSERT_LE(sorted[i - 1], sorted[i]);
        if (sorted[i - 1] == sorted[i]) {
          ASSERT_LT(perm[i - 1], perm[i]) << "not stable";
        }
      }
    }
  }
}

TEST(CountingSort, OneAndTwoThreadsGiveTheSamePermutation) {
  std::mt19937 rng(3);
  std::vector<uint32_t> keys(300001);
  for (auto& k : keys) k = rng() & 0xfffffu;
  std::vector<uint32_t> s1, s2;
  EXPECT_EQ(sortWith(1, keys, 20, s1), sortWith(2, keys, 20, s2));
  EXPECT_EQ(s1, s2);
}

TEST(CountingSort, EmptyAndSingle) {
  std::vector<uint32_t> sorted;
  EXPECT_TRUE(sortWith(2, {}, 10, sorted).empty());
  EXPECT_EQ(sortWith(2, {5}, 10, sorted), std::vector<uint32_t>{0});
}

}  // namespace sph
