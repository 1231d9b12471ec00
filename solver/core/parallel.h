// TaskPool: the only door to oneTBB. Passes see fixed blocks (blockIndex, begin, end, worker) and never TBB.
//
// Determinism contract: the split of [0, count) into blocks depends only on count and blockSize, never on
// the number of threads, and a block always runs whole on one thread. A pass that writes per-particle data,
// or per-block partial results reduced afterwards in block order, therefore gives bit-identical results on
// 1 or N threads. Each TaskPool owns its own tbb::task_arena, so two simulations with different thread
// counts coexist in one process (no tbb::global_control, no global state).
//
// Holding the team: a step is ~40 short loops. Handing each to oneTBB lets the worker go back to sleep
// between them, and waking it again costs more than a loop over a few thousand particles gains (the
// 6 000-particle pour ran slower on two threads than on one). While a Hold lives, the pool's workers
// stay inside one oneTBB task each and spin on the pool's next loop, so a loop costs two cache-line
// hand-offs instead of a wake-up. Each thread, the caller included, claims blocks from its own contiguous
// range and then from the others', so a worker that never arrives costs time, never progress. Same
// blocks, same results.
#pragma once

#include <cstdint>
#include <memory>

#include "core/function_ref.h"

namespace sph {

/// fn(blockIndex, begin, end, worker): worker is in [0, TaskPool::threadCount()), stable within a block.
using BlockFn = FunctionRef<void(uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t inWorker)>;

/// A fixed-size group of worker threads (a oneTBB arena) that runs block-parallel loops.
class TaskPool {
 public:
  /// inThreadCount <= 0 means one thread per hardware thread.
  explicit TaskPool(int inThreadCount = 0);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  /// Number of threads that may run blocks at once (the arena's concurrency).
  int threadCount() const { return m_threadCount; }

  /// Number of blocks parallelFor uses for this count and block size.
  static uint32_t blockCount(uint32_t inCount, uint32_t inBlockSize) {
    return inCount == 0 ? 0 : (inCount + inBlockSize - 1) / inBlockSize;
  }

  /// Ranges shorter than this run on the calling thread: waking a sleeping worker costs tens of
  /// microseconds on a VM, more than a pass over a few thousand particles gains from a second core.
  static constexpr uint32_t kSerialBelow = 8192;

  /// Steps of fewer particles than this hold the team (World::step): below it a wake-up per loop
  /// costs more than the loop; above it oneTBB's own split measured a few per cent faster.
  static constexpr uint32_t kHoldBelow = 65536;

  /// Runs fn over [0, inCount) cut into blocks of inBlockSize (the last may be shorter); returns when all ran.
  /// Called from inside a block, it runs serially on that thread.
  void parallelFor(uint32_t inCount, uint32_t inBlockSize, BlockFn inFn) const;

  /// Keeps the workers spinning for this pool's loops from construction to destruction (see above).
  /// Hold one around a burst of short loops started from one thread, such as a step; not nestable.
  /// With inEnable false it does nothing (oneTBB's own split is as good once loops are long).
  class Hold {
   public:
    explicit Hold(const TaskPool& inPool, bool inEnable = true);
    ~Hold();
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

   private:
    const TaskPool* m_pool;  // null when there was nothing to hold (one thread, or already held)
  };

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  int m_threadCount = 1;
};

}  // namespace sph
