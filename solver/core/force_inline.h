// SPH_FORCE_INLINE: for the few functions a hot loop calls per particle or per cell, where GCC's inlining
// budget otherwise depends on how large the calling template grew. A profile of the DFSPH dam break found
// wallDensityChange, CellGather::gather and the density pass's per-particle sums called out of line
// (together 5 % of a step, and the sums' loop invariants reloaded per particle).
#pragma once

#if defined(__GNUC__)
#define SPH_FORCE_INLINE inline __attribute__((always_inline))
#else
#define SPH_FORCE_INLINE inline
#endif
