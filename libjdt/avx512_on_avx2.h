/*
 * avx512_on_avx2.h - the AVX-512 intrinsics that kernel_avx512.c uses,
 * on AVX2: an eight-lane vector as two 256-bit halves, a mask as the
 * same 8-bit integer.  kernel_avx2.c includes it, then kernel_avx512.c,
 * so that CPUs with AVX2 but not AVX-512 run the same row kernel (the
 * same algorithm, the same bits) at half the width a step.
 *
 * Invariants:
 *  - Every lane computes what the AVX-512 instruction computes for the
 *    operands the kernel passes: the same IEEE operations (add, sub, mul,
 *    sqrt, min and max with their x86 operand order, roundings by
 *    ROUNDPD's modes, truncations to int32 with the same integer
 *    indefinite), so the kernel's costs and choices are the same bits.
 *  - Where the AVX2 instruction set has no equivalent, the emulation holds
 *    for the kernel's operand ranges only, said at each: the conversions
 *    between doubles and int64 are exact below 2^51 in magnitude (node
 *    indices and offsets: nodes a stage < 2^31, problem.c; NaN lanes are
 *    never read), _mm512_rcp14_pd is the
 *    correctly rounded 1/x (the kernel refines it by Newton steps and
 *    needs a few ulps), and the epi32 operations on 512-bit vectors use
 *    their low eight lanes (the kernel's masks are 8-bit).
 *  - Masked loads and gathers read no lane outside the mask (VMASKMOV and
 *    VGATHER mask lanes, like AVX-512's).
 *  - The names are macros over static inline functions: included after
 *    <immintrin.h>, they replace the AVX-512 ones in what follows.  GCC
 *    and Clang only (the target attribute, statement expressions).
 */
#ifndef JDT_AVX512_ON_AVX2_H
#define JDT_AVX512_ON_AVX2_H

#include <immintrin.h>
#include <stdint.h>

#define E8 static inline __attribute__((always_inline, target("avx2,fma")))

typedef struct e8d {
    __m256d lo, hi;
} e8d;
typedef struct e8i {
    __m256i lo, hi; /* eight int64, or sixteen int32 (low eight used) */
} e8i;

/* mask bits -> lanes of all ones (64-bit lanes, four at a time) */
static const int64_t e8_lanes64[16][4] __attribute__((aligned(32))) = {
    {0, 0, 0, 0},    {-1, 0, 0, 0},    {0, -1, 0, 0},    {-1, -1, 0, 0},
    {0, 0, -1, 0},   {-1, 0, -1, 0},   {0, -1, -1, 0},   {-1, -1, -1, 0},
    {0, 0, 0, -1},   {-1, 0, 0, -1},   {0, -1, 0, -1},   {-1, -1, 0, -1},
    {0, 0, -1, -1},  {-1, 0, -1, -1},  {0, -1, -1, -1},  {-1, -1, -1, -1}};

E8 __m256d e8_mlo(unsigned k)
{
    return _mm256_load_pd((const double *)e8_lanes64[k & 15u]);
}
E8 __m256d e8_mhi(unsigned k)
{
    return _mm256_load_pd((const double *)e8_lanes64[(k >> 4) & 15u]);
}
/* mask bits -> eight 32-bit lanes of all ones */
E8 __m256i e8_m32(unsigned k)
{
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32((int)(k & 255u)), bit), bit);
}
E8 unsigned e8_bits(__m256d lo, __m256d hi)
{
    return (unsigned)_mm256_movemask_pd(lo) | ((unsigned)_mm256_movemask_pd(hi) << 4);
}
E8 unsigned e8_bitsi(__m256i lo, __m256i hi)
{
    return e8_bits(_mm256_castsi256_pd(lo), _mm256_castsi256_pd(hi));
}

/* ---- doubles ---- */
/* a lane-wise operation of two vectors of type T (e8d or e8i) */
#define E8_BIN(name, T, op)                                                   \
    E8 T name(T a, T b)                                                       \
    {                                                                         \
        T r;                                                                  \
        r.lo = op(a.lo, b.lo);                                                \
        r.hi = op(a.hi, b.hi);                                                \
        return r;                                                             \
    }
E8_BIN(e8_add_pd, e8d, _mm256_add_pd)
E8_BIN(e8_sub_pd, e8d, _mm256_sub_pd)
E8_BIN(e8_mul_pd, e8d, _mm256_mul_pd)
E8_BIN(e8_min_pd, e8d, _mm256_min_pd)
E8_BIN(e8_max_pd, e8d, _mm256_max_pd)
/* a lane-wise operation of one vector of type Tin, as type Tout */
#define E8_UN(name, Tout, Tin, op)                                            \
    E8 Tout name(Tin a)                                                       \
    {                                                                         \
        Tout r;                                                               \
        r.lo = op(a.lo);                                                      \
        r.hi = op(a.hi);                                                      \
        return r;                                                             \
    }
E8_UN(e8_sqrt_pd, e8d, e8d, _mm256_sqrt_pd)

E8 e8d e8_set1_pd(double x)
{
    e8d r;
    r.lo = r.hi = _mm256_set1_pd(x);
    return r;
}
E8 e8d e8_setzero_pd(void)
{
    e8d r;
    r.lo = r.hi = _mm256_setzero_pd();
    return r;
}
E8 e8d e8_setr_pd(double a, double b, double c, double d, double e, double f, double g,
                  double h)
{
    e8d r;
    r.lo = _mm256_setr_pd(a, b, c, d);
    r.hi = _mm256_setr_pd(e, f, g, h);
    return r;
}
E8 e8d e8_abs_pd(e8d a)
{
    const __m256d s = _mm256_set1_pd(-0.0);
    e8d r;
    r.lo = _mm256_andnot_pd(s, a.lo);
    r.hi = _mm256_andnot_pd(s, a.hi);
    return r;
}
/* the correctly rounded reciprocal, in place of the 14-bit estimate */
E8 e8d e8_rcp14_pd(e8d a)
{
    const __m256d one = _mm256_set1_pd(1.0);
    e8d r;
    r.lo = _mm256_div_pd(one, a.lo);
    r.hi = _mm256_div_pd(one, a.hi);
    return r;
}
/* c - a b, fused (VFNMADD) */
E8 e8d e8_fnmadd_pd(e8d a, e8d b, e8d c)
{
    e8d r;
    r.lo = _mm256_fnmadd_pd(a.lo, b.lo, c.lo);
    r.hi = _mm256_fnmadd_pd(a.hi, b.hi, c.hi);
    return r;
}
E8 e8d e8_mask_mov_pd(e8d src, unsigned k, e8d a)
{
    e8d r;
    r.lo = _mm256_blendv_pd(src.lo, a.lo, e8_mlo(k));
    r.hi = _mm256_blendv_pd(src.hi, a.hi, e8_mhi(k));
    return r;
}
E8 e8d e8_mask_min_pd(e8d src, unsigned k, e8d a, e8d b)
{
    return e8_mask_mov_pd(src, k, e8_min_pd(a, b));
}
E8 e8d e8_mask_max_pd(e8d src, unsigned k, e8d a, e8d b)
{
    return e8_mask_mov_pd(src, k, e8_max_pd(a, b));
}
E8 e8d e8_mask_add_pd(e8d src, unsigned k, e8d a, e8d b)
{
    return e8_mask_mov_pd(src, k, e8_add_pd(a, b));
}
E8 e8d e8_loadu_pd(const double *p)
{
    e8d r;
    r.lo = _mm256_loadu_pd(p);
    r.hi = _mm256_loadu_pd(p + 4);
    return r;
}
E8 void e8_storeu_pd(double *p, e8d a)
{
    _mm256_storeu_pd(p, a.lo);
    _mm256_storeu_pd(p + 4, a.hi);
}
E8 e8d e8_maskz_loadu_pd(unsigned k, const double *p)
{
    e8d r;
    r.lo = _mm256_maskload_pd(p, _mm256_castpd_si256(e8_mlo(k)));
    r.hi = _mm256_maskload_pd(p + 4, _mm256_castpd_si256(e8_mhi(k)));
    return r;
}
E8 e8d e8_mask_loadu_pd(e8d src, unsigned k, const double *p)
{
    return e8_mask_mov_pd(src, k, e8_maskz_loadu_pd(k, p));
}
E8 void e8_mask_storeu_pd(double *p, unsigned k, e8d a)
{
    _mm256_maskstore_pd(p, _mm256_castpd_si256(e8_mlo(k)), a.lo);
    _mm256_maskstore_pd(p + 4, _mm256_castpd_si256(e8_mhi(k)), a.hi);
}
/* the predicate and the rounding are immediates: macros.  NEQ_OQ
 * (ordered and unequal) as LT or GT, the same lanes: valgrind (3.19)
 * takes VCMPPD's NEQ_OQ for NEQ_UQ (true on NaN), which test-emulation
 * catches under its valgrind setup; the choice folds at compile time. */
#define e8_cmp_pd_mask(a, b, p)                                               \
    __extension__({                                                           \
        const e8d e8a_ = (a), e8b_ = (b);                                     \
        (p) == _CMP_NEQ_OQ                                                    \
            ? e8_bits(_mm256_cmp_pd(e8a_.lo, e8b_.lo, _CMP_LT_OQ),            \
                      _mm256_cmp_pd(e8a_.hi, e8b_.hi, _CMP_LT_OQ)) |          \
                  e8_bits(_mm256_cmp_pd(e8a_.lo, e8b_.lo, _CMP_GT_OQ),        \
                          _mm256_cmp_pd(e8a_.hi, e8b_.hi, _CMP_GT_OQ))        \
            : e8_bits(_mm256_cmp_pd(e8a_.lo, e8b_.lo, p), _mm256_cmp_pd(e8a_.hi, e8b_.hi, p)); \
    })
#define e8_mask_cmp_pd_mask(k, a, b, p) ((unsigned)(k) & e8_cmp_pd_mask(a, b, p))
/* imm8 with scale 0 (the only one used): ROUNDPD's modes, same bits */
#define e8_roundscale_pd(a, r)                                                \
    __extension__({                                                           \
        const e8d e8a_ = (a);                                                 \
        e8d e8r_;                                                             \
        e8r_.lo = _mm256_round_pd(e8a_.lo, (r));                              \
        e8r_.hi = _mm256_round_pd(e8a_.hi, (r));                              \
        e8r_;                                                                 \
    })
/* GCC's _mm512_reduce_*_pd tree: halves (hi op lo), quarters (hi op
 * lo), then the pair ([0] op [1]), so that signed zeros (and sums) come
 * out the same */
#define E8_REDUCE(name, op)                                                   \
    E8 double name(e8d a)                                                     \
    {                                                                         \
        const __m256d x = _mm256_##op##_pd(a.hi, a.lo);                       \
        const __m128d b = _mm_##op##_pd(_mm256_extractf128_pd(x, 1), _mm256_castpd256_pd128(x)); \
        return _mm_cvtsd_f64(_mm_##op##_pd(b, _mm_unpackhi_pd(b, b)));        \
    }
E8_REDUCE(e8_reduce_min_pd, min)
E8_REDUCE(e8_reduce_max_pd, max)
E8_REDUCE(e8_reduce_add_pd, add)
E8 double e8_mask_reduce_min_pd(unsigned k, e8d a)
{
    return e8_reduce_min_pd(e8_mask_mov_pd(e8_set1_pd(__builtin_inf()), k, a));
}
E8 double e8_mask_reduce_max_pd(unsigned k, e8d a)
{
    return e8_reduce_max_pd(e8_mask_mov_pd(e8_set1_pd(-__builtin_inf()), k, a));
}
/* the profile's counters only */
E8 double e8_mask_reduce_add_pd(unsigned k, e8d a)
{
    return e8_reduce_add_pd(e8_mask_mov_pd(e8_setzero_pd(), k, a));
}

/* ---- conversions ---- */
E8 __m256i e8_cvttpd_epi32(e8d a)
{
    return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm256_cvttpd_epi32(a.lo)),
                                   _mm256_cvttpd_epi32(a.hi), 1);
}
/* truncation, then the sum with 1.5 2^52 whose low bits are the
 * integer: exact for |x| < 2^51 (node indices and offsets, and the walk's
 * flat index a row off the grid) */
E8 __m256i e8_cvtt64(__m256d x)
{
    const __m256d magic = _mm256_set1_pd(0x1.8p52);
    const __m256d t = _mm256_add_pd(_mm256_round_pd(x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC),
                                    magic);
    return _mm256_sub_epi64(_mm256_castpd_si256(t), _mm256_castpd_si256(magic));
}
E8_UN(e8_cvttpd_epi64, e8i, e8d, e8_cvtt64)
E8 e8d e8_cvtepi32_pd(__m256i a)
{
    e8d r;
    r.lo = _mm256_cvtepi32_pd(_mm256_castsi256_si128(a));
    r.hi = _mm256_cvtepi32_pd(_mm256_extracti128_si256(a, 1));
    return r;
}
E8 e8i e8_cvtepi32_epi64(__m256i a)
{
    e8i r;
    r.lo = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(a));
    r.hi = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(a, 1));
    return r;
}
/* the same sum backwards: exact for |v| < 2^51 (node indices) */
E8 __m256d e8_cvt64pd(__m256i v)
{
    const __m256d magic = _mm256_set1_pd(0x1.8p52);
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_add_epi64(v, _mm256_castpd_si256(magic))),
                         magic);
}
E8_UN(e8_cvtepi64_pd, e8d, e8i, e8_cvt64pd)

/* ---- int64 lanes ---- */
E8 e8i e8_set1_epi64(long long x)
{
    e8i r;
    r.lo = r.hi = _mm256_set1_epi64x(x);
    return r;
}
E8 e8i e8_setzero_si512(void)
{
    e8i r;
    r.lo = r.hi = _mm256_setzero_si256();
    return r;
}
E8_BIN(e8_add_epi64, e8i, _mm256_add_epi64)
E8_BIN(e8_sub_epi64, e8i, _mm256_sub_epi64)
/* where k's bit is set b, else a */
E8 e8i e8_mask_blend_epi64(unsigned k, e8i a, e8i b)
{
    e8i r;
    r.lo = _mm256_castpd_si256(
        _mm256_blendv_pd(_mm256_castsi256_pd(a.lo), _mm256_castsi256_pd(b.lo), e8_mlo(k)));
    r.hi = _mm256_castpd_si256(
        _mm256_blendv_pd(_mm256_castsi256_pd(a.hi), _mm256_castsi256_pd(b.hi), e8_mhi(k)));
    return r;
}
E8 e8i e8_maskz_mov_epi64(unsigned k, e8i a)
{
    e8i r;
    r.lo = _mm256_and_si256(a.lo, _mm256_castpd_si256(e8_mlo(k)));
    r.hi = _mm256_and_si256(a.hi, _mm256_castpd_si256(e8_mhi(k)));
    return r;
}
E8 e8i e8_mask_sub_epi64(e8i src, unsigned k, e8i a, e8i b)
{
    return e8_mask_blend_epi64(k, src, e8_sub_epi64(a, b));
}
E8 e8i e8_mask_add_epi64(e8i src, unsigned k, e8i a, e8i b)
{
    return e8_mask_blend_epi64(k, src, e8_add_epi64(a, b));
}
/* signed: _MM_CMPINT_EQ, LT, LE, NE, NLT, NLE (p a constant: the switch
 * folds) */
E8 unsigned e8_cmp_epi64_mask(e8i a, e8i b, int p)
{
    const unsigned eq = e8_bitsi(_mm256_cmpeq_epi64(a.lo, b.lo), _mm256_cmpeq_epi64(a.hi, b.hi));
    const unsigned gt = e8_bitsi(_mm256_cmpgt_epi64(a.lo, b.lo), _mm256_cmpgt_epi64(a.hi, b.hi));
    switch (p) {
    case _MM_CMPINT_EQ:
        return eq;
    case _MM_CMPINT_LT:
        return 255u & ~(eq | gt);
    case _MM_CMPINT_LE:
        return 255u & ~gt;
    case _MM_CMPINT_NE:
        return 255u & ~eq;
    case _MM_CMPINT_NLT:
        return eq | gt;
    case _MM_CMPINT_NLE:
        return gt;
    default:
        return 0u;
    }
}
E8 e8i e8_flip64(e8i a)
{
    const __m256i s = _mm256_set1_epi64x((long long)0x8000000000000000ull);
    e8i r;
    r.lo = _mm256_xor_si256(a.lo, s);
    r.hi = _mm256_xor_si256(a.hi, s);
    return r;
}
/* unsigned: the signed compare of the operands with their top bits flipped */
E8 unsigned e8_mask_cmp_epu64_mask(unsigned k, e8i a, e8i b, int p)
{
    return k & e8_cmp_epi64_mask(e8_flip64(a), e8_flip64(b), p);
}

/* ---- int32 lanes of 512-bit vectors (the low eight) ---- */
E8 e8i e8_castsi256_si512(__m256i a)
{
    e8i r;
    r.lo = a;
    r.hi = _mm256_setzero_si256();
    return r;
}
E8 __m256i e8_castsi512_si256(e8i a)
{
    return a.lo;
}
E8 e8i e8_set1_epi32(int x)
{
    e8i r;
    r.lo = r.hi = _mm256_set1_epi32(x);
    return r;
}
E8 e8i e8_maskz_loadu_epi32(unsigned k, const int32_t *p)
{
    e8i r;
    r.lo = _mm256_maskload_epi32((const int *)p, e8_m32(k));
    r.hi = _mm256_setzero_si256();
    return r;
}
E8 void e8_mask_storeu_epi32(int32_t *p, unsigned k, e8i a)
{
    _mm256_maskstore_epi32((int *)p, e8_m32(k), a.lo);
}
E8 unsigned e8_mask_cmpeq_epi32_mask(unsigned k, e8i a, e8i b)
{
    return k & 255u &
           (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(a.lo, b.lo)));
}
/* signed: _MM_CMPINT_LE and _MM_CMPINT_LT, the ones used */
E8 unsigned e8_mask_cmp_epi32_mask(unsigned k, e8i a, e8i b, int p)
{
    const unsigned gt = (unsigned)_mm256_movemask_ps(
        _mm256_castsi256_ps(_mm256_cmpgt_epi32(a.lo, b.lo)));
    const unsigned eq = (unsigned)_mm256_movemask_ps(
        _mm256_castsi256_ps(_mm256_cmpeq_epi32(a.lo, b.lo)));
    switch (p) {
    case _MM_CMPINT_EQ:
        return k & eq;
    case _MM_CMPINT_LT:
        return k & 255u & ~(gt | eq);
    case _MM_CMPINT_LE:
        return k & 255u & ~gt;
    case _MM_CMPINT_NE:
        return k & 255u & ~eq;
    case _MM_CMPINT_NLT:
        return k & (gt | eq);
    case _MM_CMPINT_NLE:
        return k & gt;
    default:
        return 0u;
    }
}

/* ---- gathers (the scale an immediate: macros) ---- */
/* Four loads in place of VGATHER, which is microcoded on AMD's Zen 2
 * (on one, the paper preset took some 7% (nearest) and 10% (bilinear)
 * less time so); -DE8_HW_GATHER takes the instruction.  Masked-off lanes
 * read base[0] (the kernel's bases are its tables' starts, or one past
 * in a table of two or more) and keep src. */
#if !defined(E8_HW_GATHER)
/* lanes m of p[idx] (scale 8, doubles: the only one the kernel passes),
 * src in the others */
E8 __m256d e8_gather4(__m256d src, const double *p, __m256i idx, __m256d m)
{
    const __m256i z = _mm256_and_si256(idx, _mm256_castpd_si256(m));
    const __m128i a = _mm256_castsi256_si128(z), b = _mm256_extracti128_si256(z, 1);
    const __m128d l = _mm_loadh_pd(_mm_load_sd(p + _mm_cvtsi128_si64(a)), p + _mm_extract_epi64(a, 1));
    const __m128d h = _mm_loadh_pd(_mm_load_sd(p + _mm_cvtsi128_si64(b)), p + _mm_extract_epi64(b, 1));
    return _mm256_blendv_pd(src, _mm256_insertf128_pd(_mm256_castpd128_pd256(l), h, 1), m);
}
#define e8_g64(s, p, i, m, sc) e8_gather4((s), (p), (i), (m))
#define e8_g32(s, p, i, m, sc) e8_gather4((s), (p), _mm256_cvtepi32_epi64(i), (m))
/* lanes m of p[idx] into *lo and p[idx + 1] into *hi, src in the others
 * (a bilinear cell's two corners on one theta3 node): each lane's pair
 * one 16-byte load, the indices through memory, two unpacks sort them
 * into lanes; masked-off lanes read p[0] and p[1] */
E8 void e8_gather_pair4(__m256d src, const double *p, __m256i idx, __m256d m,
                        __m256d *lo, __m256d *hi)
{
    long long q[4] __attribute__((aligned(32)));
    __m256d x, y;
    _mm256_store_si256((__m256i *)(void *)q, _mm256_and_si256(idx, _mm256_castpd_si256(m)));
    x = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + q[0])),
                             _mm_loadu_pd(p + q[2]), 1);
    y = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + q[1])),
                             _mm_loadu_pd(p + q[3]), 1);
    *lo = _mm256_blendv_pd(src, _mm256_unpacklo_pd(x, y), m);
    *hi = _mm256_blendv_pd(src, _mm256_unpackhi_pd(x, y), m);
}
#else
E8 void e8_gather_pair4(__m256d src, const double *p, __m256i idx, __m256d m,
                        __m256d *lo, __m256d *hi)
{
    *lo = _mm256_mask_i64gather_pd(src, p, idx, m, 8);
    *hi = _mm256_mask_i64gather_pd(src, p + 1, idx, m, 8);
}
#define e8_g64(s, p, i, m, sc) _mm256_mask_i64gather_pd((s), (p), (i), (m), sc)
#define e8_g32(s, p, i, m, sc) _mm256_mask_i32gather_pd((s), (p), (i), (m), sc)
#endif
#define e8_mask_i64gather_pd(src, k, idx, base, scale)                        \
    __extension__({                                                           \
        const e8d e8s_ = (src);                                               \
        const unsigned e8k_ = (unsigned)(k);                                  \
        const e8i e8x_ = (idx);                                               \
        const double *e8p_ = (base);                                          \
        e8d e8r_;                                                             \
        e8r_.lo = e8_g64(e8s_.lo, e8p_, e8x_.lo, e8_mlo(e8k_), scale); \
        e8r_.hi = e8_g64(e8s_.hi, e8p_, e8x_.hi, e8_mhi(e8k_), scale); \
        e8r_;                                                                 \
    })
#define e8_mask_i32gather_pd(src, k, idx, base, scale)                        \
    __extension__({                                                           \
        const e8d e8s_ = (src);                                               \
        const unsigned e8k_ = (unsigned)(k);                                  \
        const __m256i e8x_ = (idx);                                           \
        const double *e8p_ = (base);                                          \
        e8d e8r_;                                                             \
        e8r_.lo = e8_g32(e8s_.lo, e8p_, _mm256_castsi256_si128(e8x_), \
                                           e8_mlo(e8k_), scale);              \
        e8r_.hi = e8_g32(e8s_.hi, e8p_, _mm256_extracti128_si256(e8x_, 1), \
                                           e8_mhi(e8k_), scale);              \
        e8r_;                                                                 \
    })

/* e8_gather_pair4 on both halves: kernel_avx512.c's gather_pair */
E8 void e8_gather_pair(e8d src, unsigned k, e8i idx, const double *p, e8d *lo, e8d *hi)
{
    e8_gather_pair4(src.lo, p, idx.lo, e8_mlo(k), &lo->lo, &hi->lo);
    e8_gather_pair4(src.hi, p, idx.hi, e8_mhi(k), &lo->hi, &hi->hi);
}

/* ---- the names kernel_avx512.c uses (some are macros in the
 * compiler's headers) ---- */
#undef __m512d
#define __m512d e8d
#undef __m512i
#define __m512i e8i
#undef _mm512_add_pd
#define _mm512_add_pd e8_add_pd
#undef _mm512_sub_pd
#define _mm512_sub_pd e8_sub_pd
#undef _mm512_mul_pd
#define _mm512_mul_pd e8_mul_pd
#undef _mm512_min_pd
#define _mm512_min_pd e8_min_pd
#undef _mm512_max_pd
#define _mm512_max_pd e8_max_pd
#undef _mm512_set1_pd
#define _mm512_set1_pd e8_set1_pd
#undef _mm512_setzero_pd
#define _mm512_setzero_pd e8_setzero_pd
#undef _mm512_setr_pd
#define _mm512_setr_pd e8_setr_pd
#undef _mm512_abs_pd
#define _mm512_abs_pd e8_abs_pd
#undef _mm512_sqrt_pd
#define _mm512_sqrt_pd e8_sqrt_pd
#undef _mm512_rcp14_pd
#define _mm512_rcp14_pd e8_rcp14_pd
#undef _mm512_fnmadd_pd
#define _mm512_fnmadd_pd e8_fnmadd_pd
#undef _mm512_mask_mov_pd
#define _mm512_mask_mov_pd e8_mask_mov_pd
#undef _mm512_mask_min_pd
#define _mm512_mask_min_pd e8_mask_min_pd
#undef _mm512_mask_max_pd
#define _mm512_mask_max_pd e8_mask_max_pd
#undef _mm512_mask_add_pd
#define _mm512_mask_add_pd e8_mask_add_pd
#undef _mm512_loadu_pd
#define _mm512_loadu_pd e8_loadu_pd
#undef _mm512_storeu_pd
#define _mm512_storeu_pd e8_storeu_pd
#undef _mm512_maskz_loadu_pd
#define _mm512_maskz_loadu_pd e8_maskz_loadu_pd
#undef _mm512_mask_loadu_pd
#define _mm512_mask_loadu_pd e8_mask_loadu_pd
#undef _mm512_mask_storeu_pd
#define _mm512_mask_storeu_pd e8_mask_storeu_pd
#undef _mm512_cmp_pd_mask
#define _mm512_cmp_pd_mask e8_cmp_pd_mask
#undef _mm512_mask_cmp_pd_mask
#define _mm512_mask_cmp_pd_mask e8_mask_cmp_pd_mask
#undef _mm512_roundscale_pd
#define _mm512_roundscale_pd e8_roundscale_pd
#undef _mm512_reduce_min_pd
#define _mm512_reduce_min_pd e8_reduce_min_pd
#undef _mm512_mask_reduce_min_pd
#define _mm512_mask_reduce_min_pd e8_mask_reduce_min_pd
#undef _mm512_mask_reduce_max_pd
#define _mm512_mask_reduce_max_pd e8_mask_reduce_max_pd
#undef _mm512_mask_reduce_add_pd
#define _mm512_mask_reduce_add_pd e8_mask_reduce_add_pd
#undef _mm512_cvttpd_epi32
#define _mm512_cvttpd_epi32 e8_cvttpd_epi32
#undef _mm512_cvttpd_epi64
#define _mm512_cvttpd_epi64 e8_cvttpd_epi64
#undef _mm512_cvtepi32_pd
#define _mm512_cvtepi32_pd e8_cvtepi32_pd
#undef _mm512_cvtepi32_epi64
#define _mm512_cvtepi32_epi64 e8_cvtepi32_epi64
#undef _mm512_cvtepi64_pd
#define _mm512_cvtepi64_pd e8_cvtepi64_pd
#undef _mm512_set1_epi64
#define _mm512_set1_epi64 e8_set1_epi64
#undef _mm512_setzero_si512
#define _mm512_setzero_si512 e8_setzero_si512
#undef _mm512_add_epi64
#define _mm512_add_epi64 e8_add_epi64
#undef _mm512_sub_epi64
#define _mm512_sub_epi64 e8_sub_epi64
#undef _mm512_mask_blend_epi64
#define _mm512_mask_blend_epi64 e8_mask_blend_epi64
#undef _mm512_maskz_mov_epi64
#define _mm512_maskz_mov_epi64 e8_maskz_mov_epi64
#undef _mm512_mask_sub_epi64
#define _mm512_mask_sub_epi64 e8_mask_sub_epi64
#undef _mm512_mask_add_epi64
#define _mm512_mask_add_epi64 e8_mask_add_epi64
#undef _mm512_cmp_epi64_mask
#define _mm512_cmp_epi64_mask e8_cmp_epi64_mask
#undef _mm512_mask_cmp_epu64_mask
#define _mm512_mask_cmp_epu64_mask e8_mask_cmp_epu64_mask
#undef _mm512_castsi256_si512
#define _mm512_castsi256_si512 e8_castsi256_si512
#undef _mm512_castsi512_si256
#define _mm512_castsi512_si256 e8_castsi512_si256
#undef _mm512_set1_epi32
#define _mm512_set1_epi32 e8_set1_epi32
#undef _mm512_maskz_loadu_epi32
#define _mm512_maskz_loadu_epi32 e8_maskz_loadu_epi32
#undef _mm512_mask_storeu_epi32
#define _mm512_mask_storeu_epi32 e8_mask_storeu_epi32
#undef _mm512_mask_cmpeq_epi32_mask
#define _mm512_mask_cmpeq_epi32_mask e8_mask_cmpeq_epi32_mask
#undef _mm512_mask_cmp_epi32_mask
#define _mm512_mask_cmp_epi32_mask e8_mask_cmp_epi32_mask
#undef _mm512_mask_i64gather_pd
#define _mm512_mask_i64gather_pd e8_mask_i64gather_pd
#undef _mm512_mask_i32gather_pd
#define _mm512_mask_i32gather_pd e8_mask_i32gather_pd

#endif
