// LSD radix sort by cell key built from counting-sort passes (see counting_sort.h for the scheme).
#include "grid/counting_sort.h"

#include <algorithm>
#include <numeric>

#include "core/assert.h"
#include "core/parallel.h"

namespace sph {
namespace {

// At most 2^11 = 2048 buckets per pass: the histogram of one block fits in L1.
constexpr uint32_t kMaxDigitBits = 11;
// At most 64 blocks: enough parallel slack for many threads, small serial prefix sum.
constexpr uint32_t kMaxBlocks = 64;
// Below this a block is not worth a task: small sorts run inline (10k particles: 0.17 -> 0.12 ms on 2 threads).
constexpr uint32_t kMinBlockSize = 16384;

// One counting sort over the whole key when the table is at most this wide and not much larger than the
// item count (the grid's table is at most 4n keys): its histograms then cost no more than the items.
constexpr uint32_t kMaxSinglePassBits = 22;
// Below this a block is not worth a task in the single pass either.
constexpr uint32_t kMinSinglePassBlock = 32768;

// The whole key as one digit. The blocks are the threads' share of the items, since a stable sort's
// result does not depend on how the items are cut; the input is usually the last step's sorted order, so
// each block's histogram and scatter walk the table almost in order (one stream instead of one per digit).
// The prefix sum runs over key ranges in parallel and is the start table.
void singlePass(const TaskPool& inPool, std::vector<uint32_t>& ioKeys, uint32_t inKeyBits,
                std::vector<uint32_t>& outPerm, CountingSortScratch& ioScratch, std::vector<uint32_t>& outStarts) {
  const uint32_t n = static_cast<uint32_t>(ioKeys.size());
  const uint32_t radix = 1u << inKeyBits;
  const uint32_t wanted = std::max<uint32_t>(1, static_cast<uint32_t>(inPool.threadCount()));
  // Histograms of at most 8n counts in all (32 bytes per item): many threads over a table of 4n keys
  // share out fewer, larger blocks instead of taking a table each.
  const uint64_t byMemory = std::max<uint64_t>(1, 8 * uint64_t(n) / radix);
  const uint32_t blocks = static_cast<uint32_t>(
      std::min<uint64_t>({uint64_t(wanted), byMemory, uint64_t(std::max<uint32_t>(1, n / kMinSinglePassBlock))}));
  const uint32_t blockSize = (n + blocks - 1) / blocks;
  ioScratch.keysB.resize(n);
  ioScratch.counts.resize(std::size_t(blocks) * radix);
  outStarts.resize(std::size_t(radix) + 1);
  const uint32_t* keys = ioKeys.data();
  uint32_t* counts = ioScratch.counts.data();
  uint32_t* starts = outStarts.data();

  // 1. Histogram per block.
  inPool.parallelFor(n, blockSize, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    uint32_t* c = counts + std::size_t(inBlock) * radix;
    std::fill(c, c + radix, 0u);
    for (uint32_t i = inBegin; i < inEnd; ++i) ++c[keys[i]];
  });
  // 2. Exclusive prefix sum in (key, block) order, over key ranges: each range's total, the ranges'
  //    offsets (serial, a few entries), then each range's offsets from its own.
  const uint32_t rangeSize = std::max<uint32_t>(16384, radix / 16);
  const uint32_t ranges = TaskPool::blockCount(radix, rangeSize);
  std::vector<uint32_t> base(ranges + 1, 0);
  inPool.parallelFor(radix, rangeSize, [&](uint32_t inRange, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    uint32_t total = 0;
    for (uint32_t b = 0; b < blocks; ++b) {
      const uint32_t* c = counts + std::size_t(b) * radix;
      for (uint32_t k = inBegin; k < inEnd; ++k) total += c[k];
    }
    base[inRange + 1] = total;
  });
  for (uint32_t r = 0; r < ranges; ++r) base[r + 1] += base[r];
  SPH_ASSERT(base[ranges] == n);
  inPool.parallelFor(radix, rangeSize, [&](uint32_t inRange, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    uint32_t running = base[inRange];
    for (uint32_t k = inBegin; k < inEnd; ++k) {
      starts[k] = running;
      for (uint32_t b = 0; b < blocks; ++b) {
        uint32_t& c = counts[std::size_t(b) * radix + k];
        const uint32_t count = c;
        c = running;
        running += count;
      }
    }
  });
  starts[radix] = n;
  // 3. Scatter per block, in input order (stable).
  uint32_t* keysOut = ioScratch.keysB.data();
  uint32_t* perm = outPerm.data();
  inPool.parallelFor(n, blockSize, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    uint32_t* offset = counts + std::size_t(inBlock) * radix;
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      const uint32_t key = keys[i];
      const uint32_t dst = offset[key]++;
      keysOut[dst] = key;
      perm[dst] = i;
    }
  });
  ioKeys.swap(ioScratch.keysB);
}

}  // namespace

bool countingSortByKey(const TaskPool& inPool, std::vector<uint32_t>& ioKeys, uint32_t inKeyBits,
                       std::vector<uint32_t>& outPerm, CountingSortScratch& ioScratch,
                       std::vector<uint32_t>* outStarts) {
  const uint32_t n = static_cast<uint32_t>(ioKeys.size());
  outPerm.resize(n);
  if (n == 0) return false;
  const uint32_t keyBits = std::max<uint32_t>(1, inKeyBits);
  if (outStarts && keyBits <= kMaxSinglePassBits && (uint64_t(1) << keyBits) <= 4 * std::max<uint64_t>(n, 65536)) {
    singlePass(inPool, ioKeys, keyBits, outPerm, ioScratch, *outStarts);
    return true;
  }
  const uint32_t passes = (keyBits + kMaxDigitBits - 1) / kMaxDigitBits;
  const uint32_t digitBits = (keyBits + passes - 1) / passes;
  const uint32_t radix = 1u << digitBits;
  const uint32_t blockSize = std::max(kMinBlockSize, (n + kMaxBlocks - 1) / kMaxBlocks);
  const uint32_t blocks = TaskPool::blockCount(n, blockSize);

  ioScratch.keysB.resize(n);
  ioScratch.indexA.resize(n);
  ioScratch.indexB.resize(n);
  ioScratch.counts.assign(std::size_t(blocks) * radix, 0);

  uint32_t* keysIn = ioKeys.data();
  uint32_t* keysOut = ioScratch.keysB.data();
  uint32_t* idxIn = ioScratch.indexA.data();
  uint32_t* idxOut = ioScratch.indexB.data();
  uint32_t* counts = ioScratch.counts.data();

  for (uint32_t pass = 0; pass < passes; ++pass) {
    const uint32_t shift = pass * digitBits;
    const bool firstPass = pass == 0;
    // 1. Histogram per block.
    inPool.parallelFor(n, blockSize, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      uint32_t* c = counts + std::size_t(inBlock) * radix;
      std::fill(c, c + radix, 0u);
      for (uint32_t i = inBegin; i < inEnd; ++i) ++c[(keysIn[i] >> shift) & (radix - 1)];
    });
    // 2. Exclusive prefix sum in (digit, block) order: all of digit 0 (block 0, 1, ...), then digit 1.
    uint32_t running = 0;
    for (uint32_t d = 0; d < radix; ++d) {
      for (uint32_t b = 0; b < blocks; ++b) {
        uint32_t& c = counts[std::size_t(b) * radix + d];
        const uint32_t count = c;
        c = running;
        running += count;
      }
    }
    SPH_ASSERT(running == n);
    // 3. Scatter per block, in input order (stable).
    inPool.parallelFor(n, blockSize, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      uint32_t* offset = counts + std::size_t(inBlock) * radix;
      for (uint32_t i = inBegin; i < inEnd; ++i) {
        const uint32_t key = keysIn[i];
        const uint32_t dst = offset[(key >> shift) & (radix - 1)]++;
        keysOut[dst] = key;
        idxOut[dst] = firstPass ? i : idxIn[i];
      }
    });
    std::swap(keysIn, keysOut);
    std::swap(idxIn, idxOut);
  }
  // After an odd number of passes the sorted keys sit in keysB: move them back into ioKeys.
  if (keysIn != ioKeys.data()) std::copy(keysIn, keysIn + n, ioKeys.data());
  std::vector<uint32_t>& sortedIndex = idxIn == ioScratch.indexA.data() ? ioScratch.indexA : ioScratch.indexB;
  outPerm.swap(sortedIndex);
  return false;
}

}  // namespace sph
