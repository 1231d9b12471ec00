// PairList: each particle's neighbours with one precomputed vector per pair, for passes that run many
// times over positions that do not move (DFSPH's Jacobi iterations: Bender & Koschier 2017 sec. 4 solve
// with x fixed, so W_ij and grad W_ij are the same in every iteration; SPlisHSPlasH keeps neighbour lists
// for the same reason). A pass that builds it (the density pass, which visits every pair anyway) writes,
// per pair, the neighbour's offset (4 j: the byte offset of its float, the float offset of its 16-byte
// record) and G_ij = m_j grad W_ij, its components in 16-bit fixed point with
// the list's step gStep (10 bytes in all; the largest |G| is 32 767 steps, so a component is within
// 1.5e-5 of the largest |G| of its float value, and G_ji = -G_ij holds exactly); an iteration then reads
// contiguous pairs and gathers only the neighbour's changing value (velocity or pressure) instead of
// re-packing and re-testing all candidates of the 27 cells. Each particle's run is padded to a whole
// number of batches with pairs (i, i, G = 0), which add nothing, so a pass reads whole batches with no
// tail mask and every offset it loads is a particle's.
//
// Storage is per pass block (the same fixed blocks every pass uses), so blocks build in parallel without
// a count-then-fill pass, and each particle records where its pairs sit in its block.
#pragma once

#include <cstdint>
#include <vector>

#include "simd/wide.h"

namespace sph {
class CellGrid;
}

namespace sph {

/// The pairs of the particles of one pass block; a cache line of its own, since its size is written per
/// particle while the neighbouring block fills on the other thread.
struct alignas(64) PairBlock {
  std::vector<int32_t> j;           ///< neighbour offset 4 j (simd::loadLanes: no shift per lane)
  std::vector<int16_t> gx, gy, gz;  ///< m_j grad W_ij in steps of PairList::gStep
  std::vector<float> r;           ///< |x_ij|, only when the list is built with distances (else empty)
  uint32_t size = 0;              ///< pairs written

  /// Room for inMore pairs plus one batch of slack (compressed stores write a whole batch, and the
  /// padding completes one).
  void reserve(uint32_t inMore, bool inDistances) {
    const std::size_t need = std::size_t(size) + inMore + simd::kWidthW;
    if (j.size() >= need && (!inDistances || r.size() >= need)) return;
    const std::size_t cap = need * 3 / 2;
    j.resize(cap, 0), gx.resize(cap, 0), gy.resize(cap, 0), gz.resize(cap, 0);
    if (inDistances) r.resize(cap, 0.0f);
  }
};

/// Pairs of every particle, valid for the positions they were built from.
struct PairList {
  std::vector<PairBlock> blocks;
  std::vector<uint32_t> begin, end;  ///< per particle: its pairs in its block (end - begin: whole batches)
  uint32_t count = 0;                ///< particles the list was built for (0 = not built)
  float gStep = 1.0f;                ///< G_ij per fixed-point unit
  bool distances = false;            ///< the builder also writes each pair's |x_ij| (PairBlock::r), for
                                     ///< radial weights other than the kernel's (a viscosity Laplacian)

  /// Prepares for inN particles in inBlockCount pass blocks; keeps the blocks' memory.
  void reset(uint32_t inN, uint32_t inBlockCount) {
    if (blocks.size() < inBlockCount) blocks.resize(inBlockCount);
    for (PairBlock& b : blocks) b.size = 0;
    begin.resize(inN);
    end.resize(inN);
    count = inN;
  }
};

/// A pair list together with each particle's record (vx, vy, vz, V = m / rho) as they stand after a DFSPH
/// solve: what a neighbour sum over velocities needs, without walking the cells. Empty when not current.
struct ListedPairs {
  const PairList* pairs = nullptr;
  const float* records = nullptr;
};

/// Particles per block of the passes over a pair list: finer than the pass blocks that build the lists
/// (a listed pass has no per-block set-up, and the pour's 10 000 particles in 256-blocks make 40, so
/// both threads finish together); a sub-block reads the pair block it lies in.
inline constexpr uint32_t kListBlock = 256;

/// Calls inFn(offset, gx, gy, gz) for each W-pair batch of particle i's pairs in inBlock: offset points at
/// the batch's W neighbour offsets 4 j (runs are padded to whole batches), and G_ij is in the list's fixed-
/// point units (the sums are linear in it, so a pass multiplies its sums by PairList::gStep once).
template <class F, class Fn>
inline void forEachPair(const PairBlock& inBlock, uint32_t inBegin, uint32_t inEnd, Fn&& inFn) {
  constexpr int W = simd::Traits<F>::kWidth;
  for (uint32_t k = inBegin; k < inEnd; k += W)
    inFn(inBlock.j.data() + k, simd::loadFixed16(inBlock.gx.data() + k, F{}), simd::loadFixed16(inBlock.gy.data() + k, F{}),
         simd::loadFixed16(inBlock.gz.data() + k, F{}));
}

/// Where a neighbour sum finds each particle's neighbours: always the cell grid; and, when the step holds
/// a pair list with distances for the current positions and (v, V) records for the current velocities,
/// that list (no candidate tests, no kernel on non-neighbours).
struct NeighbourSource {
  const CellGrid& grid;
  ListedPairs pairList{};  ///< empty unless the step vouches that it matches the positions and velocities
};

}  // namespace sph
