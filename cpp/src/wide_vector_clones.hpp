#pragma once
// PI2KCCA_WIDE_VECTOR_CLONES marks a function whose arithmetic is element by element (no
// sum across vector lanes, every multiply-add an explicit std::fma or none): GCC compiles
// it twice, for the build's target and for x86-64-v4 (AVX-512), with everything it calls
// inlined into each copy (`flatten`), and the dynamic loader picks the copy the CPU runs.
// The library's own target leaves AVX-512 out (CMakeLists.txt: Eigen's products would
// change their blocking, and so their sums' bits), but an element-wise loop gives the same
// bits at any vector width, so these loops take 8 doubles a step where the CPU has it
// (docs/design.md §6: Eq. 5's exponentials in half the time). Elsewhere (another compiler
// or CPU family, a build without PI2KCCA_NATIVE) the function is compiled once, as before.
// With GCC 12 such a function must have external linkage (of one file only, it is not
// copied) and must not throw (a call to it from the same file loses its exception path:
// the throw ends the program).
//
// PI2KCCA_WIDE_VECTOR_TARGET marks instead a function compiled for AVX-512 alone (named by
// its features: GCC 12 lets the build's -mno-avx512f override an "arch=" here), to be
// called only where wide_vectors() is true: for a loop whose 8-lane form lays its data into
// registers differently from the 4-lane one (not a sum in another order), written out in
// both forms. Such a function may be local to its file and may throw.
#if defined(PI2KCCA_WIDE_CLONES) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define PI2KCCA_WIDE_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "default"), flatten))
// (Only where the build's own target fuses multiply-adds as the AVX-512 code does.)
#ifdef __FMA__
#define PI2KCCA_HAS_WIDE_VECTORS 1
#define PI2KCCA_WIDE_VECTOR_TARGET __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx512cd")))
#endif
#else
#define PI2KCCA_WIDE_VECTOR_CLONES
#endif

namespace pi2kcca::detail {

/// True where the build has PI2KCCA_WIDE_VECTOR_TARGET code, the CPU runs it and a test has
/// not asked for the narrow paths (wide_vectors.cpp).
bool wide_vectors();

/// For tests: the narrow paths even where the CPU has AVX-512 (true), or the CPU's choice
/// again (false), so that a test can compare the two bit for bit on one machine.
void use_narrow_vectors(bool narrow);

}  // namespace pi2kcca::detail
