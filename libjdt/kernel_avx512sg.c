/*
 * kernel_avx512sg.c - kernel_avx512.c's scans again, with each gather as
 * eight loads (JDT_KERNEL_SCALAR_GATHER): the default on AMD CPUs with
 * AVX-512, where VGATHER holds up the row kernel; its entry points as
 * *_avx512sg.
 *
 * Invariants: those of kernel_avx512.c.  A gather's loads read the same
 * doubles as the instruction, so every cost, bound and result has the
 * same bits.  Built where the AVX-512 kernel is; chosen at run time by
 * kern_isa() (kernel.c).
 */
#include "internal.h"

#if defined(JDT_HAVE_AVX512_KERNEL)
#define JDT_KERNEL_SCALAR_GATHER 1
#define kern_min_avx512 kern_min_avx512sg
#define kern_scan_avx512 kern_scan_avx512sg
#define kern_scan_batch_avx512 kern_scan_batch_avx512sg
#define kern_rows_avx512 kern_rows_avx512sg

#include "kernel_avx512.c"
#else
typedef int kernel_avx512sg_empty; /* ISO C: a translation unit is not empty */
#endif
