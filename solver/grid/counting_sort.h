// Stable, deterministic parallel sort of particle indices by cell key: one counting sort over the whole key
// when the key table is small enough (the grid's usual case), else an LSD radix sort whose every pass is
// one counting sort (per-block histogram, prefix sum over (digit, block), scatter per block).
//
//   pass p over digit d = (key >> shift) & (radix - 1):
//     1. histogram   block b counts its digits            counts[b][d]        (parallel over blocks)
//     2. prefix sum  offset[b][d] = sum_{d'<d} all + sum_{b'<b} counts[b'][d] (serial, radix x blocks)
//     3. scatter     block b writes its items in order to offset[b][d]++     (parallel over blocks)
//
// Blocks depend only on the item count, never on the thread count, so the result is the same on 1 or N
// threads, and each pass is stable, so equal keys keep their previous (already sorted) order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace sph {

class TaskPool;

/// Reusable scratch of countingSortByKey (kept between steps to avoid reallocation).
struct CountingSortScratch {
  std::vector<uint32_t> keysB, indexA, indexB, counts;
};

/// Sorts [0, n) by inKeys (each < 2^inKeyBits) stably. outPerm[i] = index of the i-th smallest key,
/// ioKeys is replaced by the sorted keys. Given outStarts, a key table of at most 2^22 keys and 4
/// max(n, 65536) is sorted in one counting pass, whose prefix sum also fills outStarts (2^inKeyBits + 1
/// entries: the first sorted index with key >= k, then n); returns whether it did.
bool countingSortByKey(const TaskPool& inPool, std::vector<uint32_t>& ioKeys, uint32_t inKeyBits,
                       std::vector<uint32_t>& outPerm, CountingSortScratch& ioScratch,
                       std::vector<uint32_t>* outStarts = nullptr);

}  // namespace sph
