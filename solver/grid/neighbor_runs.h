// NeighborRuns: the candidate neighbours of one cell as at most 18 disjoint, contiguous index ranges of the
// cell-sorted particle arrays (9 rows of 3 cells, each row possibly split where the key table wraps).
// A pass loads straight from [begin, end) of each run, W lanes at a time; no neighbour lists exist.
#pragma once

#include <cstdint>

#include "sph/enums.h"

namespace sph {

/// Half-open range of particle indices in sorted order.
struct ParticleRun {
  uint32_t begin, end;
};

/// Disjoint runs covering every candidate neighbour of one cell.
struct NeighborRuns {
  static constexpr int kMaxRuns = 18;
  ParticleRun runs[kMaxRuns];
  int count = 0;
  /// Total candidates over all runs.
  uint32_t candidates() const {
    uint32_t total = 0;
    for (int r = 0; r < count; ++r) total += runs[r].end - runs[r].begin;
    return total;
  }
};

}  // namespace sph
