// The single translation unit that includes oneTBB (see parallel.h for the determinism contract).
#include "core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace sph {

struct TaskPool::Impl {
  explicit Impl(int inThreads) : arena(inThreads) {}
  mutable tbb::task_arena arena;
};

TaskPool::TaskPool(int inThreadCount) {
  const int hardware = std::max(1, tbb::info::default_concurrency());
  m_threadCount = inThreadCount <= 0 ? hardware : inThreadCount;
  m_impl = std::make_unique<Impl>(m_threadCount);
}

TaskPool::~TaskPool() = default;

void TaskPool::parallelFor(uint32_t inCount, uint32_t inBlockSize, BlockFn inFn) const {
  if (inCount == 0) return;
  const uint32_t blockSize = std::max<uint32_t>(1, inBlockSize);
  const uint32_t blocks = blockCount(inCount, blockSize);
  auto runBlock = [&](uint32_t inBlock, uint32_t inWorker) {
    const uint32_t begin = inBlock * blockSize;
    const uint32_t end = std::min(inCount, begin + blockSize);
    inFn(inBlock, begin, end, inWorker);
  };
  // One block, one thread, or too little work to pay for waking a worker: run inline, no task overhead
  // (a serial scheduler still progresses). The blocks and their order are the same either way.
  if (blocks == 1 || m_threadCount == 1 || inCount < kSerialBelow) {
    for (uint32_t b = 0; b < blocks; ++b) runBlock(b, 0);
    return;
  }
  m_impl->arena.execute([&] {
    // simple_partitioner with grain 1 over block indices: each task is exactly one of our fixed blocks.
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, blocks, 1),
        [&](const tbb::blocked_range<uint32_t>& inRange) {
          const int slot = tbb::this_task_arena::current_thread_index();
          const uint32_t worker = slot < 0 ? 0u : static_cast<uint32_t>(slot);
          for (uint32_t b = inRange.begin(); b != inRange.end(); ++b) runBlock(b, worker);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace sph
