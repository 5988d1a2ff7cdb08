#pragma once
// CDPM_AVX2_CLONE before a function definition: GCC also compiles an AVX2 copy of it, chosen at
// load time where the CPU has AVX2 (the build stays baseline x86-64). AVX2 does not enable FMA,
// so the vectorised loops do the same IEEE operations per lane as the scalar code.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define CDPM_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define CDPM_AVX2_CLONE
#endif
