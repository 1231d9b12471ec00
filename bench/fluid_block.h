// A cubic block of fluid particles on a jittered lattice, the benchmarks' common input: spacing s,
// neighbour radius 2s, so each particle has ~33 neighbours as in an SPH fluid.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "particles/particle_store.h"

namespace sph::bench {

/// Fills the store with about inN particles (the next cube n^3 >= inN is trimmed to inN exactly).
inline void makeFluidBlock(ParticleStore& ioStore, uint32_t inN, float inSpacing, uint32_t inRandomSeed = 1) {
  const uint32_t side = static_cast<uint32_t>(std::ceil(std::cbrt(static_cast<double>(inN))));
  ioStore.resize(inN);
  std::mt19937 rng(inRandomSeed);
  std::uniform_real_distribution<float> jitter(-0.05f * inSpacing, 0.05f * inSpacing);
  float* x = ioStore.floats(ParticleStore::kPosX);
  float* y = ioStore.floats(ParticleStore::kPosY);
  float* z = ioStore.floats(ParticleStore::kPosZ);
  uint32_t* id = ioStore.uints(ParticleStore::kId);
  for (uint32_t i = 0; i < inN; ++i) {
    const uint32_t a = i % side, b = (i / side) % side, c = i / (side * side);
    x[i] = float(a) * inSpacing + jitter(rng);
    y[i] = float(b) * inSpacing + jitter(rng);
    z[i] = float(c) * inSpacing + jitter(rng);
    id[i] = i;
  }
}

}  // namespace sph::bench
