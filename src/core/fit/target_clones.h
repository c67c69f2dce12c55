// Run-time dispatch for a hot function of plain arithmetic: GCC compiles it
// twice, for the x86-64 baseline and for x86-64-v3 (AVX2, FMA),
// and picks one when the program loads. The clones are local symbols and
// what they call out of line stays baseline code, so nothing wider leaks
// into another file's copy of an inline function (the library is built for
// the baseline: src/CMakeLists.txt).
#pragma once

// Clang 14 refuses clones of a member function called before its
// definition; its builds (scripts/tsan) take the baseline code.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define MLSURF_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MLSURF_TARGET_CLONES
#endif
