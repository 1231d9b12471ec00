// Stable, deterministic parallel sort of particle indices by cell key. Two forms of one counting sort:
//
//   single pass (key table <= 2^22 keys and <= 4 max(n, 65536): the grid's usual case)
//     1. histogram   block b counts its keys               counts[b][k]        (parallel over blocks)
//     2. prefix sum  offset[b][k] = sum_{k'<k} all + sum_{b'<b} counts[b'][k]  (parallel over key ranges);
//                    offset[0][k] is the first sorted index of key k: the grid's start table, for free
//     3. scatter     block b writes its items in order to offset[b][k]++      (parallel over blocks)
//   The input is usually the last step's sorted order, so each block walks the table almost in order.
//
//   LSD radix (wider tables): the same three steps per digit d = (key >> shift) & (radix - 1), at most
//   11 bits per pass so that one block's histogram stays in L1, the prefix sum serial over (digit, block).
//
// A stable sort's result is unique, so neither form depends on how the items are cut into blocks: 1 and N
// threads give the same permutation, and equal keys keep their previous (already sorted) order.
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
