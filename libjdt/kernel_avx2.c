/*
 * kernel_avx2.c - kernel_avx512.c's scans on x86-64 CPUs with AVX2 and
 * FMA but not AVX-512: the same source, its AVX-512 intrinsics on pairs
 * of 256-bit halves (avx512_on_avx2.h), its entry points as *_avx2.
 *
 * Invariants: those of kernel_avx512.c, which hold here because each
 * emulated intrinsic computes, lane by lane, the bits of the AVX-512 one
 * for the operands that file passes (avx512_on_avx2.h says where it
 * narrows the range).  Built only where the compiler supports the target
 * attribute; chosen at run time by kern_isa() (kernel.c).
 */
#include "internal.h"

#if defined(JDT_HAVE_AVX2_KERNEL)
#define JDT_KERNEL_ON_AVX2 1
#include "avx512_on_avx2.h"

#define TGT __attribute__((target("avx2,fma")))
#define kern_min_avx512 kern_min_avx2
#define kern_scan_avx512 kern_scan_avx2
#define kern_scan_batch_avx512 kern_scan_batch_avx2
#define kern_rows_avx512 kern_rows_avx2

#include "kernel_avx512.c"
#else
typedef int kernel_avx2_empty; /* ISO C: a translation unit is not empty */
#endif
