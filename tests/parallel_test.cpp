// TaskPool: every index is visited once, blocks are fixed by size (not by threads), pools coexist, a held
// team changes nothing but the speed.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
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

// A held team runs thousands of short loops back to back (as a step does): every block of every loop
// runs exactly once, on a worker index in range, the blocks' results match an unheld pool's, and a
// loop started inside a block runs to completion on that thread.
TEST(TaskPool, HeldTeamRunsEveryBlockOnceAndNestsSerially) {
  for (int threads : {1, 2, 3}) {
    TaskPool pool(threads);
    std::vector<float> held(5000, 1.0f), plain(5000, 1.0f);
    auto pass = [](std::vector<float>& ioX, uint32_t inBegin, uint32_t inEnd) {
      for (uint32_t i = inBegin; i < inEnd; ++i) ioX[i] = std::sqrt(ioX[i] * 1.5f + float(i));
    };
    for (int r = 0; r < 200; ++r)
      pool.parallelFor(5000, 256, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) { pass(plain, inBegin, inEnd); });
    std::vector<std::atomic<int>> hits(5000);
    std::atomic<int> nested{0}, badWorker{0};
    {
      const TaskPool::Hold team(pool);
      const TaskPool::Hold again(pool);  // a second hold is a no-op, not a deadlock
      for (int r = 0; r < 200; ++r) {
        pool.parallelFor(5000, 256, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t inWorker) {
          if (inWorker >= static_cast<uint32_t>(pool.threadCount())) badWorker.fetch_add(1);
          pass(held, inBegin, inEnd);
          if (r == 0) {
            for (uint32_t i = inBegin; i < inEnd; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
            pool.parallelFor(100, 10, [&](uint32_t, uint32_t inB, uint32_t inE, uint32_t) {
              nested.fetch_add(static_cast<int>(inE - inB));
            });
          }
        });
      }
    }
    EXPECT_EQ(badWorker.load(), 0);
    for (auto& h : hits) ASSERT_EQ(h.load(), 1);
    EXPECT_EQ(nested.load(), 100 * static_cast<int>(TaskPool::blockCount(5000, 256)));
    EXPECT_EQ(held, plain);
    // After the hold, the pool works as before.
    std::atomic<int> after{0};
    pool.parallelFor(20000, 1000, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) { after += int(inEnd - inBegin); });
    EXPECT_EQ(after.load(), 20000);
  }
}

}  // namespace sph
