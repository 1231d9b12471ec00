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

}  // namespace

void countingSortByKey(const TaskPool& inPool, std::vector<uint32_t>& ioKeys, uint32_t inKeyBits,
                       std::vector<uint32_t>& outPerm, CountingSortScratch& ioScratch) {
  const uint32_t n = static_cast<uint32_t>(ioKeys.size());
  outPerm.resize(n);
  if (n == 0) return;
  const uint32_t keyBits = std::max<uint32_t>(1, inKeyBits);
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
}

}  // namespace sph
