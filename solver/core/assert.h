// SPH_ASSERT: programmer-error checks, on in Debug and with -DSPH_ASSERTS=ON, compiled away otherwise.
// Bad input never reaches an assert: loaders return Result<T> and the step reports StepStatus flags.
#pragma once

#include <cstdio>
#include <cstdlib>

#if defined(SPH_ENABLE_ASSERTS)
#define SPH_ASSERT(cond)                                                                   \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: SPH_ASSERT(%s) failed\n", __FILE__, __LINE__, #cond);   \
      std::abort();                                                                        \
    }                                                                                      \
  } while (false)
#else
#define SPH_ASSERT(cond) ((void)sizeof(cond))
#endif
