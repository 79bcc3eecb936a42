#pragma once

/// PPTRACK_VECTOR_CLONES before a function whose loops are plain C++ that the compiler
/// vectorises: on x86-64 GCC also builds it for AVX2 + FMA (x86-64-v3) and picks the version the
/// CPU runs at load time; elsewhere it is nothing.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PPTRACK_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PPTRACK_VECTOR_CLONES
#endif
