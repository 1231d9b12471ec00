// AirField: the air above the tea as the steam effect simulates it, for renderers, tools and tests. A
// uniform grid of cells, x fastest; every field is per cell. Water is counted in kilograms so that what
// the tea released is accounted for: released = vapour in the air + mist + what left the grid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/math.h"

namespace sph {

struct AirField {
  int nx = 0, ny = 0, nz = 0;
  Vec3 origin;                      ///< the grid's lower corner [m]
  float cell = 0.0f;                ///< cell edge [m]
  std::vector<float> mist;          ///< liquid water of the mist [kg/m^3]: what steam looks like
  std::vector<float> vapour;        ///< water vapour above the room's humidity [kg/m^3]
  std::vector<float> temperature;   ///< air temperature [deg C]
  std::vector<uint8_t> solid;       ///< 1 where a solid fills the cell
  double time = 0.0;                ///< simulated time of the last air step [s]
  uint64_t steps = 0;               ///< air steps taken
  double released = 0.0;            ///< [kg] of vapour the tea has released into the grid's region
  double leftGrid = 0.0;            ///< [kg] of vapour and mist carried out of the grid (or released outside it)

  std::size_t cells() const { return std::size_t(nx) * ny * nz; }
  std::size_t index(int inI, int inJ, int inK) const { return std::size_t(inI) + std::size_t(nx) * (std::size_t(inJ) + std::size_t(ny) * inK); }
  /// Centre of cell (i, j, k).
  Vec3 centre(int inI, int inJ, int inK) const {
    return origin + Vec3{(float(inI) + 0.5f) * cell, (float(inJ) + 0.5f) * cell, (float(inK) + 0.5f) * cell};
  }
  /// Water in the air above the room's humidity [kg], as vapour and as mist.
  double vapourMass() const { return sum(vapour); }
  double mistMass() const { return sum(mist); }

 private:
  double sum(const std::vector<float>& inF) const {
    double s = 0.0;
    for (float f : inF) s += f;
    return s * double(cell) * cell * cell;
  }
};

}  // namespace sph
