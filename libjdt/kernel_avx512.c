/*
 * kernel_avx512.c - kern_scan for x86-64 CPUs with AVX-512F, eight
 * controls a vector, with the argmin fused into the loop.
 *
 * Invariants (on top of kernel.c's):
 *  - Each lane computes the portable kernel's C expressions with the same
 *    IEEE operations (no FMA), so the costs are the same bits.
 *  - Lanes outside the box, and lanes past hi, never load: the gathers are
 *    masked, and such lanes hold +inf, which never wins.
 *  - Per lane the strict < keeps the first (lowest u) of equal costs; the
 *    final reduction takes the lowest index among the lanes that hold the
 *    minimum, so the result is the lowest u of the whole interval.
 *  - Built only where the compiler supports the target attribute; chosen
 *    at run time by kern_isa() (kernel.c) from the CPU's feature bits.
 */
#include "internal.h"

#if defined(JDT_HAVE_AVX512_KERNEL)
#include <immintrin.h>

#define TGT __attribute__((target("avx512f,avx2")))

/* Indices travel as doubles (exact below 2^53), so every mask and blend
 * is plain AVX-512F. */
TGT static int32_t reduce(__m512d vmin, __m512d vidx, double *best)
{
    const double b = _mm512_reduce_min_pd(vmin);
    const __mmask8 at = _mm512_cmp_pd_mask(vmin, _mm512_set1_pd(b), _CMP_EQ_OQ);
    *best = b;
    if (!(b < INFINITY))
        return -1;
    return (int32_t)_mm512_mask_reduce_min_pd(at, vidx);
}

/* The node's constants, broadcast. */
typedef struct bcast {
    __m512d thmin, thmax, wmin, wmax, dt, h2, thw, w, a0, ia1, q0, q1, q2;
} bcast;

/* Eight controls from tau (lanes in m): P and the successor (th2, w2);
 * returns the lanes of m whose successor lies in the box. */
TGT static inline __mmask8 lanes(const double *tau, __mmask8 m,
                                 const bcast *c, __m512d *P, __m512d *th2,
                                 __m512d *w2)
{
    const __m512d t = _mm512_maskz_loadu_pd(m, tau);
    const __m512d alpha = _mm512_mul_pd(_mm512_sub_pd(t, c->a0), c->ia1);
    __mmask8 in = m;
    *P = _mm512_add_pd(
        c->q0, _mm512_mul_pd(alpha, _mm512_add_pd(c->q1, _mm512_mul_pd(alpha, c->q2))));
    *th2 = _mm512_add_pd(c->thw, _mm512_mul_pd(alpha, c->h2));
    *w2 = _mm512_add_pd(c->w, _mm512_mul_pd(alpha, c->dt));
    in = _mm512_mask_cmp_pd_mask(in, *th2, c->thmin, _CMP_GE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *th2, c->thmax, _CMP_LE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *w2, c->wmin, _CMP_GE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *w2, c->wmax, _CMP_LE_OQ);
    return in;
}

/* The lanes of controls u..u+7 that are <= hi. */
TGT static inline __mmask8 tail(int32_t u, int32_t hi)
{
    const int32_t left = hi - u + 1;
    return left >= 8 ? (__mmask8)0xff : (__mmask8)((1u << left) - 1u);
}

/* Per lane, keep the lower cost and its index (strict <: the first of
 * equal costs, as lanes see increasing u). */
TGT static inline void keep_min(__m512d cost, __m512d uvec, __m512d *vmin,
                                __m512d *vidx)
{
    const __mmask8 lt = _mm512_cmp_pd_mask(cost, *vmin, _CMP_LT_OQ);
    *vmin = _mm512_mask_mov_pd(*vmin, lt, cost);
    *vidx = _mm512_mask_mov_pd(*vidx, lt, uvec);
}

TGT int32_t kern_scan_avx512(const kern_grid *K, const double *V,
                             const kern_node *nd, int32_t lo, int32_t hi,
                             double *best)
{
    const __m512d ihth = _mm512_set1_pd(K->ihth), ihw = _mm512_set1_pd(K->ihw);
    const __m512d inf = _mm512_set1_pd(INFINITY), half = _mm512_set1_pd(0.5);
    const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
    const __m256i nw = _mm256_set1_epi32(K->nw);
    const __m512d step8 = _mm512_set1_pd(8.0);
    __m512d uvec = _mm512_add_pd(_mm512_set1_pd((double)lo),
                                 _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7));
    __m512d vmin = inf, vidx = _mm512_set1_pd(-1.0);
    const __m512d thmin = _mm512_set1_pd(K->thmin), wmin = _mm512_set1_pd(K->wmin);
    const __m512d dt = _mm512_set1_pd(K->dt);
    const bcast c = {thmin, _mm512_set1_pd(K->thmax), wmin,
                     _mm512_set1_pd(K->wmax), dt, _mm512_set1_pd(K->half_dt2),
                     _mm512_set1_pd(nd->th + nd->w * K->dt), _mm512_set1_pd(nd->w),
                     _mm512_set1_pd(nd->a0), _mm512_set1_pd(nd->inv_a1),
                     _mm512_set1_pd(nd->q[0]), _mm512_set1_pd(nd->q[1]),
                     _mm512_set1_pd(nd->q[2])};
    int32_t u;

    if (K->interp == JDT_INTERP_NEAREST) {
        const __m256i nth1 = _mm256_set1_epi32(K->nth - 1);
        const __m256i nw1 = _mm256_set1_epi32(K->nw - 1);
        for (u = lo; u <= hi; u += 8) {
            __m512d P, th2, w2;
            const __mmask8 in = lanes(K->tau + u, tail(u, hi), &c, &P, &th2, &w2);
            __m256i i, j, o;
            __m512d v, cost;
            /* in-box lanes: x >= min, so the position is >= 0 */
            i = _mm512_cvttpd_epi32(_mm512_add_pd(
                _mm512_mul_pd(_mm512_sub_pd(th2, thmin), ihth), half));
            j = _mm512_cvttpd_epi32(_mm512_add_pd(
                _mm512_mul_pd(_mm512_sub_pd(w2, wmin), ihw), half));
            i = _mm256_min_epi32(i, nth1);
            j = _mm256_min_epi32(j, nw1);
            o = _mm256_add_epi32(_mm256_mullo_epi32(i, nw), j);
            v = _mm512_mask_i32gather_pd(inf, in, o, V, 8);
            cost = _mm512_mask_add_pd(inf, in, _mm512_mul_pd(dt, P), v);
            keep_min(cost, uvec, &vmin, &vidx);
            uvec = _mm512_add_pd(uvec, step8);
        }
    } else {
        const __m256i nth2 = _mm256_set1_epi32(K->nth - 2);
        const __m256i nw2 = _mm256_set1_epi32(K->nw - 2);
        const __m256i zi = _mm256_setzero_si256();
        for (u = lo; u <= hi; u += 8) {
            __m512d P, th2, w2;
            const __mmask8 in = lanes(K->tau + u, tail(u, hi), &c, &P, &th2, &w2);
            __m512d ux, uy, fx, fy, r00, r01, r10, r11, a, b, v, cost, omfx, omfy;
            __m256i i, j, o, o1;
            ux = _mm512_mul_pd(_mm512_sub_pd(th2, thmin), ihth);
            uy = _mm512_mul_pd(_mm512_sub_pd(w2, wmin), ihw);
            i = _mm512_cvttpd_epi32(ux);
            j = _mm512_cvttpd_epi32(uy);
            i = _mm256_max_epi32(_mm256_min_epi32(i, nth2), zi);
            j = _mm256_max_epi32(_mm256_min_epi32(j, nw2), zi);
            fx = _mm512_sub_pd(ux, _mm512_cvtepi32_pd(i));
            fy = _mm512_sub_pd(uy, _mm512_cvtepi32_pd(j));
            fx = _mm512_max_pd(_mm512_min_pd(fx, one), zero);
            fy = _mm512_max_pd(_mm512_min_pd(fy, one), zero);
            o = _mm256_add_epi32(_mm256_mullo_epi32(i, nw), j);
            o1 = _mm256_add_epi32(o, nw);
            r00 = _mm512_mask_i32gather_pd(zero, in, o, V, 8);
            r01 = _mm512_mask_i32gather_pd(zero, in, o, V + 1, 8);
            r10 = _mm512_mask_i32gather_pd(zero, in, o1, V, 8);
            r11 = _mm512_mask_i32gather_pd(zero, in, o1, V + 1, 8);
            omfy = _mm512_sub_pd(one, fy);
            omfx = _mm512_sub_pd(one, fx);
            a = _mm512_add_pd(_mm512_mul_pd(omfy, r00), _mm512_mul_pd(fy, r01));
            a = _mm512_mask_mov_pd(a, _mm512_cmp_pd_mask(fy, one, _CMP_GE_OQ), r01);
            a = _mm512_mask_mov_pd(a, _mm512_cmp_pd_mask(fy, zero, _CMP_LE_OQ), r00);
            b = _mm512_add_pd(_mm512_mul_pd(omfy, r10), _mm512_mul_pd(fy, r11));
            b = _mm512_mask_mov_pd(b, _mm512_cmp_pd_mask(fy, one, _CMP_GE_OQ), r11);
            b = _mm512_mask_mov_pd(b, _mm512_cmp_pd_mask(fy, zero, _CMP_LE_OQ), r10);
            v = _mm512_add_pd(_mm512_mul_pd(omfx, a), _mm512_mul_pd(fx, b));
            v = _mm512_mask_mov_pd(v, _mm512_cmp_pd_mask(fx, one, _CMP_GE_OQ), b);
            v = _mm512_mask_mov_pd(v, _mm512_cmp_pd_mask(fx, zero, _CMP_LE_OQ), a);
            cost = _mm512_mask_add_pd(inf, in, _mm512_mul_pd(dt, P), v);
            keep_min(cost, uvec, &vmin, &vidx);
            uvec = _mm512_add_pd(uvec, step8);
        }
    }
    return reduce(vmin, vidx, best);
}
#else
typedef int kernel_avx512_empty; /* ISO C: a translation unit is not empty */
#endif
