// FluidView: the raw column pointers of one step, taken from the ParticleStore after the sort. Passes read
// const pointers and write only their own columns, each particle only its own entry: no atomics, no locks.
#pragma once

#include <cstdint>

#include "particles/particle_store.h"

namespace sph {

/// Column pointers for one step (valid until the store is resized or permuted).
struct FluidView {
  uint32_t n = 0;
  float *x, *y, *z;
  float *vx, *vy, *vz;
  float *ax, *ay, *az;
  float *rho, *p, *m;
  float* pOverRho2;     ///< p / rho^2, written by the equation of state for the pressure force
  float* vol;           ///< particle volume m / rho, written by the equation of state (effects read it)
  float *wgx, *wgy, *wgz;  ///< wall density gradient sum_k Phi'(d_k) n_k, written by the density pass
};

/// Builds the view; the extra columns must exist in the store.
inline FluidView makeFluidView(ParticleStore& ioStore, ColumnId inPOverRho2, ColumnId inVol, ColumnId inWgx,
                               ColumnId inWgy, ColumnId inWgz) {
  using S = ParticleStore;
  FluidView v;
  v.n = ioStore.size();
  v.x = ioStore.floats(S::kPosX);
  v.y = ioStore.floats(S::kPosY);
  v.z = ioStore.floats(S::kPosZ);
  v.vx = ioStore.floats(S::kVelX);
  v.vy = ioStore.floats(S::kVelY);
  v.vz = ioStore.floats(S::kVelZ);
  v.ax = ioStore.floats(S::kAccX);
  v.ay = ioStore.floats(S::kAccY);
  v.az = ioStore.floats(S::kAccZ);
  v.rho = ioStore.floats(S::kDensity);
  v.p = ioStore.floats(S::kPressure);
  v.m = ioStore.floats(S::kMass);
  v.pOverRho2 = ioStore.floats(inPOverRho2);
  v.vol = ioStore.floats(inVol);
  v.wgx = ioStore.floats(inWgx);
  v.wgy = ioStore.floats(inWgy);
  v.wgz = ioStore.floats(inWgz);
  return v;
}

/// Particles per parallel block in the neighbour passes (fixed: results do not depend on thread count).
/// 256: the pour's 10 000 particles make 40 blocks, so the threads' last blocks end close together; with
/// 1024 (10 blocks) the DFSPH density pass took 0.545 instead of 0.487 ms per step (alternating runs),
/// while the 10k-1M step benchmarks stayed within their noise.
inline constexpr uint32_t kPassBlock = 256;

/// Particles per block in the streaming loops (a few loads and stores per particle: integration, the
/// sort's gather, the solver's per-particle updates). Within a held step (TaskPool::Hold) a 10 000-particle
/// loop then splits over both threads; in 8 192-blocks it ran on the caller alone while the other thread
/// spun, a fifth of that thread's time in the pour. Element-wise, so results do not depend on it.
inline constexpr uint32_t kStreamBlock = 2048;

}  // namespace sph
