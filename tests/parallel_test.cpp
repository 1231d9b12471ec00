// TaskPool: every index is visited once, blocks are fixed by size (not by threads), pools coexist.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace sph {

TEST(TaskPool, VisitsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    TaskPool pool(threads);
    std::vector<std::atomic<int>> hits(100003);
    pool.parallelFor(100003, 1000, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t inWorker) {
      EXPECT_LT(inWorker, static_cast<uint32_t>(pool.threadCount()));
      for (uint32_t i = inBegin; i < inEnd; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
    });
    for (auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
}

TEST(TaskPool, BlocksDependOnlyOnCountAndSize) {
  for (int threads : {1, 2, 3}) {
    TaskPool pool(threads);
    std::vector<uint32_t> begins(TaskPool::blockCount(10500, 1000), 0xffffffffu);
    pool.parallelFor(10500, 1000, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      begins[inBlock] = inBegin;
      EXPECT_EQ(inEnd, std::min<uint32_t>(inBegin + 1000, 10500));
    });
    for (uint32_t b = 0; b < begins.size(); ++b) EXPECT_EQ(begins[b], b * 1000);
  }
}

TEST(TaskPool, EmptyRangeRunsNothingAndPoolsCoexist) {
  TaskPool a(1), b(2);
  int calls = 0;
  a.parallelFor(0, 16, [&](uint32_t, uint32_t, uint32_t, uint32_t) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(a.threadCount(), 1);
  EXPECT_EQ(b.threadCount(), 2);
}

}  // namespace sph
