// Cell coordinates and the hashed cell key of the uniform grid.
//
// A cell is (ix, iy, iz) = floor(p / cellSize), computed in double and clamped to +-2^62, so the domain
// is unbounded: negative, far and even huge coordinates get a valid cell, and clamping keeps adjacent cells
// adjacent (it is monotone), so no neighbour is ever lost. NaN coordinates go to -2^62.
//
// The key is a row key plus ix:   key = (rowKey(iy, iz) + ix) mod tableSize
// so the three cells (ix-1..ix+1) of one row are three consecutive keys, i.e. one contiguous run of the
// key-sorted particle arrays: the 27-cell neighbourhood is 9 runs. Two cells may share a key (a collision);
// that puts foreign particles into a run, which the distance test rejects: it costs time, never
// correctness.
//
// Two row keys (KeyScheme), chosen per rebuild:
//   Linear  rowKey = (iy - oy) * sx + (iz - oz) * sx * sy - ox, strides fitted to the particles' cell box:
//           no collisions inside the box, and rows y +- 1 sit sx keys away, so the 9 runs of a particle lie
//           close together in memory (cache-friendly, like a dense grid). Outside the box it wraps mod the
//           table: unbounded, and still exact.
//   Mixed   rowKey = a 64-bit multiply-xorshift hash of (iy, iz): used when the box is too large for the
//           table (a few far-flung particles), so that wrapping does not alias whole slabs.
#pragma once

#include <cmath>
#include <cstdint>

namespace sph {

/// Integer coordinates of a grid cell.
struct CellCoord {
  int64_t x, y, z;
  friend bool operator==(const CellCoord&, const CellCoord&) = default;
};

/// Largest |cell coordinate|; keeps neighbour arithmetic (+-1) far from int64 overflow.
inline constexpr double kMaxCellCoord = 4611686018427387904.0;  // 2^62

/// floor(inP * inInvCell), clamped to +-2^62, as a double (an integer); NaN maps to -2^62.
inline double cellCoordAsDouble(float inP, double inInvCell) {
  double c = std::floor(static_cast<double>(inP) * inInvCell);
  // Branchless clamp (maxsd/minsd); a NaN fails the first comparison and lands on -2^62.
  c = c > -kMaxCellCoord ? c : -kMaxCellCoord;
  return c < kMaxCellCoord ? c : kMaxCellCoord;
}

/// floor(inP * inInvCell), clamped; NaN maps to -2^62.
inline int64_t cellCoord1(float inP, double inInvCell) {
  return static_cast<int64_t>(cellCoordAsDouble(inP, inInvCell));
}

/// The cell holding a point.
inline CellCoord cellOf(float inX, float inY, float inZ, double inInvCell) {
  return {cellCoord1(inX, inInvCell), cellCoord1(inY, inInvCell), cellCoord1(inZ, inInvCell)};
}

/// Hash of a grid row (all cells sharing iy and iz): a 64-bit multiply-xorshift mix.
inline uint64_t rowHash(int64_t inY, int64_t inZ) {
  uint64_t h = static_cast<uint64_t>(inY) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<uint64_t>(inZ) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ull;
  h ^= h >> 32;
  return h;
}

/// How cell coordinates map to keys; all arithmetic is modulo 2^64, then masked to the table.
struct KeyScheme {
  bool linear = false;   ///< Linear (fitted strides) or Mixed (hashed rows)
  bool collisionFree = false;  ///< Linear and the whole padded box fits the table: one cell per key
  uint32_t mask = 0;     ///< tableSize - 1, tableSize a power of two
  int64_t ox = 0, oy = 0, oz = 0;  ///< origin cell of the fitted box
  uint64_t sx = 1, sxy = 1;        ///< strides of y and z in keys
  int64_t ny = 0, nz = 0;          ///< padded box extent in y and z (cells); x's is sx

  /// Key of cell inC.
  uint32_t key(const CellCoord& inC) const {
    uint64_t row;
    if (linear) {
      row = static_cast<uint64_t>(inC.y - oy) * sx + static_cast<uint64_t>(inC.z - oz) * sxy -
            static_cast<uint64_t>(ox);
    } else {
      row = rowHash(inC.y, inC.z);
    }
    return static_cast<uint32_t>((row + static_cast<uint64_t>(inC.x)) & mask);
  }

  /// key() of a collision-free scheme for a cell inside its padded box, from the cell's coordinates as
  /// doubles (cellCoordAsDouble): there the key is the cell's offset in the box, an integer below the
  /// table size and exact in double. Outside the box the result is clamped to [0, mask] and means nothing.
  /// It holds the scheme's fields as doubles, converted once per loop rather than per particle.
  struct InBox {
    double ox, oy, oz, sx, sxy, top;
    uint32_t key(double inX, double inY, double inZ) const {
      double k = (inX - ox) + (inY - oy) * sx + (inZ - oz) * sxy;
      k = k > 0.0 ? k : 0.0;
      k = k < top ? k : top;
      return static_cast<uint32_t>(k);
    }
  };
  InBox inBox() const { return {double(ox), double(oy), double(oz), double(sx), double(sxy), double(mask)}; }
};

}  // namespace sph
