// countingSortByKey: sorted, stable, a true permutation, and identical on 1 and 2 threads.
#include "grid/counting_sort.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>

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

// The single counting pass (a table of at most 4 max(n, 65536) keys) also returns the start table: the
// first sorted index of each key. Wider tables take the radix passes and say so.
TEST(CountingSort, SinglePassFillsTheStartTable) {
  for (const auto& [n, bits] : {std::pair{200000u, 12u}, std::pair{70000u, 18u}, std::pair{1000u, 14u}}) {
    std::mt19937 rng(n);
    std::vector<uint32_t> keys(n);
    for (auto& k : keys) k = rng() & ((1u << bits) - 1u);
    for (int threads : {1, 2, 8}) {  // 8: more blocks than this machine has cores (6 at 200 000 items)
      TaskPool pool(threads);
      CountingSortScratch scratch;
      std::vector<uint32_t> sorted = keys, perm, starts;
      ASSERT_TRUE(countingSortByKey(pool, sorted, bits, perm, scratch, &starts));
      ASSERT_EQ(starts.size(), (std::size_t(1) << bits) + 1);
      std::vector<uint32_t> below(std::size_t(1) << bits, 0);  // keys below k, counted directly
      for (uint32_t k : keys) ++below[k];
      uint32_t running = 0;
      for (std::size_t k = 0; k < below.size(); ++k) {
        ASSERT_EQ(starts[k], running) << "key " << k << ", " << threads << " threads";
        running += below[k];
      }
      EXPECT_EQ(starts.back(), n);
      for (uint32_t i = 0; i < n; ++i) {
        ASSERT_EQ(sorted[i], keys[perm[i]]);
        if (i > 0) {
          ASSERT_TRUE(sorted[i - 1] < sorted[i] || perm[i - 1] < perm[i]) << "not sorted and stable";
        }
      }
    }
  }
  TaskPool pool(2);
  CountingSortScratch scratch;
  std::vector<uint32_t> keys(1000, 7), perm, starts;
  EXPECT_FALSE(countingSortByKey(pool, keys, 21, perm, scratch, &starts)) << "2^21 keys for 1 000 items: radix";
}

TEST(CountingSort, EmptyAndSingle) {
  std::vector<uint32_t> sorted;
  EXPECT_TRUE(sortWith(2, {}, 10, sorted).empty());
  EXPECT_EQ(sortWith(2, {5}, 10, sorted), std::vector<uint32_t>{0});
}

}  // namespace sph
