// Names the build's instruction set and checks at start-up that the CPU has it, so a binary built with
// SPH_SIMD=avx512 on another machine fails with a message instead of SIGILL in the first pass.
#include "simd/wide.h"

namespace sph::simd {

const char* isaName() { return Traits<FloatW>::kName; }

const char* checkCpuSupport() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
#if defined(__AVX512F__)
  if (!__builtin_cpu_supports("avx512f"))
    return "this CPU lacks AVX-512, which this build requires; rebuild with -DSPH_SIMD=avx2 (or auto)";
#endif
#if defined(__AVX2__)
  if (!__builtin_cpu_supports("avx2"))
    return "this CPU lacks AVX2, which this build requires; rebuild with -DSPH_SIMD=sse4 (or auto)";
#endif
#if defined(__SSE4_2__)
  if (!__builtin_cpu_supports("sse4.2"))
    return "this CPU lacks SSE4.2, which this build requires; rebuild with -DSPH_SIMD=scalar (or auto)";
#endif
#endif
  return "";
}

}  // namespace sph::simd
