#pragma once
// CDPM_DEMAND(cond): a broken internal invariant aborts with file and line, in every build type.
// Bad user input never reaches it: boundaries throw cdpm::InputError instead.
#include <cstdio>
#include <cstdlib>

#define CDPM_DEMAND(cond)                                                          \
  do {                                                                             \
    if (!(cond)) {                                                                 \
      std::fprintf(stderr, "%s:%d: internal invariant failed: %s\n", __FILE__,      \
                   __LINE__, #cond);                                               \
      std::abort();                                                                \
    }                                                                              \
  } while (false)
