// Point-set generators shared by the grid tests and benchmarks-in-tests: random clouds, lattices,
// points on cell borders, far and negative offsets, duplicates.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "particles/particle_store.h"

namespace sph::test {

struct Points {
  std::vector<float> x, y, z;
  void add(float inX, float inY, float inZ) {
    x.push_back(inX);
    y.push_back(inY);
    z.push_back(inZ);
  }
  uint32_t size() const { return static_cast<uint32_t>(x.size()); }
};

/// Uniform random points in [lo, hi)^3.
inline Points randomPoints(uint32_t inN, float inLo, float inHi, uint32_t inRandomSeed) {
  std::mt19937 rng(inRandomSeed);
  std::uniform_real_distribution<float> u(inLo, inHi);
  Points p;
  for (uint32_t i = 0; i < inN; ++i) p.add(u(rng), u(rng), u(rng));
  return p;
}

/// n^3 lattice with spacing s starting at origin o.
inline Points lattice(uint32_t inN, float inS, float inO) {
  Points p;
  for (uint32_t k = 0; k < inN; ++k)
    for (uint32_t j = 0; j < inN; ++j)
      for (uint32_t i = 0; i < inN; ++i) p.add(inO + float(i) * inS, inO + float(j) * inS, inO + float(k) * inS);
  return p;
}

/// Loads points into a store's position columns and numbers them in the id column.
inline void fillStore(ParticleStore& ioStore, const Points& inP) {
  ioStore.resize(inP.size());
  for (uint32_t i = 0; i < inP.size(); ++i) {
    ioStore.floats(ParticleStore::kPosX)[i] = inP.x[i];
    ioStore.floats(ParticleStore::kPosY)[i] = inP.y[i];
    ioStore.floats(ParticleStore::kPosZ)[i] = inP.z[i];
    ioStore.uints(ParticleStore::kId)[i] = i;
  }
}

}  // namespace sph::test
