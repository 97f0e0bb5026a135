/*
 * test-emulation.c - white-box check of avx512_on_avx2.h, the AVX-512
 * intrinsics that the row kernel's AVX2 build (kernel_avx2.c) runs on.
 *
 * Each emulated intrinsic is compared, lane by lane and bit for bit, with
 * the instruction's semantics written out here in scalar C from Intel's
 * descriptions (not from the header): MINPD/MAXPD return the second
 * operand where either is NaN or both are zero; the _OQ predicates are
 * false on NaN (NEQ_OQ too); ROUNDPD's four modes; CVTTPD2DQ gives
 * 0x80000000 for NaN and out-of-range values; the masked operations keep
 * the source lane where the bit is clear; masked loads, stores and
 * gathers (and the pair gather of a cell's two corners) touch no
 * masked-off lane (those lanes point at unmapped or
 * guarded memory here); GCC's reduction trees for the minimum and
 * maximum; FNMADD fused.  Inputs: random doubles of every magnitude,
 * signed zeros, infinities, NaNs, integers and half-integers.  Where the
 * header narrows a range (the int64 conversions below 2^51, RCP14 as the
 * exact reciprocal) the check holds it to that range and, for RCP14, to
 * the instruction's documented error bound (2^-14 relative).  Skips (77)
 * where the build or the CPU has no AVX2 kernel.
 */
#define _DEFAULT_SOURCE 1
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(JDT_HAVE_AVX2_KERNEL)
#include <sys/mman.h>
#include <unistd.h>

#include "avx512_on_avx2.h"

#define T __attribute__((target("avx2,fma")))

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double any_double(void)
{
    const uint64_t r = next();
    switch (r % 10) {
    case 0:
        return (r >> 8) % 2 ? 0.0 : -0.0;
    case 1:
        return (r >> 8) % 2 ? INFINITY : -INFINITY;
    case 2:
        return NAN;
    case 3: /* integers and half-integers, ties of the roundings */
        return 0.5 * (double)((int64_t)(next() % 2001) - 1000);
    case 4: /* any bits */
    {
        double d;
        uint64_t b = next();
        memcpy(&d, &b, sizeof d);
        return d;
    }
    case 5: /* near int32's and int64's ends */
        return ldexp((double)(next() % 4000) / 2000.0, (int)(next() % 64)) *
               ((r >> 8) % 2 ? 1.0 : -1.0);
    default:
        return ((double)(next() >> 11) / 9007199254740992.0 - 0.5) *
               ldexp(1.0, (int)(next() % 80) - 40);
    }
}

static uint64_t bits(double d)
{
    uint64_t b;
    memcpy(&b, &d, sizeof b);
    return b;
}

static int fails;
static void check(int ok, const char *what, int lane, double a, double b)
{
    if (!ok && fails++ < 20)
        fprintf(stderr, "emulation: %s lane %d: %a %a\n", what, lane, a, b);
}

static double x86_min(double a, double b) { return a < b ? a : b; }
static double x86_max(double a, double b) { return a > b ? a : b; }

static void load8(e8d *v, const double *x)
{
    memcpy(&v->lo, x, 32);
    memcpy(&v->hi, x + 4, 32);
}
static void store8(double *x, e8d v)
{
    memcpy(x, &v.lo, 32);
    memcpy(x + 4, &v.hi, 32);
}
static void load8i(e8i *v, const int64_t *x)
{
    memcpy(&v->lo, x, 32);
    memcpy(&v->hi, x + 4, 32);
}
static void store8i(int64_t *x, e8i v)
{
    memcpy(x, &v.lo, 32);
    memcpy(x + 4, &v.hi, 32);
}

/* the bits of r[l] against want, lane by lane */
static void same8(const char *what, const double *r, const double *want)
{
    int l;
    for (l = 0; l < 8; l++)
        check(bits(r[l]) == bits(want[l]) || (r[l] != r[l] && want[l] != want[l]), what, l,
              r[l], want[l]);
}

T static void arith(void)
{
    double a[8], b[8], c[8], r[8], w[8];
    e8d va, vb, vc, s;
    unsigned k;
    int l;
    for (l = 0; l < 8; l++) {
        a[l] = any_double();
        b[l] = any_double();
        c[l] = any_double();
    }
    k = (unsigned)(next() & 255u);
    load8(&va, a);
    load8(&vb, b);
    load8(&vc, c);
#define BIN(name, expr)                                                       \
    store8(r, _mm512_##name(va, vb));                                         \
    for (l = 0; l < 8; l++)                                                   \
        w[l] = (expr);                                                        \
    same8(#name, r, w);
    BIN(add_pd, a[l] + b[l])
    BIN(sub_pd, a[l] - b[l])
    BIN(mul_pd, a[l] * b[l])
    BIN(min_pd, x86_min(a[l], b[l]))
    BIN(max_pd, x86_max(a[l], b[l]))
#undef BIN
    store8(r, _mm512_abs_pd(va));
    for (l = 0; l < 8; l++) {
        const uint64_t m = bits(a[l]) & 0x7fffffffffffffffull;
        memcpy(&w[l], &m, sizeof m);
    }
    same8("abs_pd", r, w);
    store8(r, _mm512_sqrt_pd(va));
    for (l = 0; l < 8; l++)
        w[l] = sqrt(a[l]);
    same8("sqrt_pd", r, w);
    store8(r, _mm512_fnmadd_pd(va, vb, vc));
    for (l = 0; l < 8; l++)
        w[l] = fma(-a[l], b[l], c[l]);
    same8("fnmadd_pd", r, w);
    store8(r, _mm512_rcp14_pd(va));
    for (l = 0; l < 8; l++)
        if (isfinite(a[l]) && a[l] != 0.0 && fabs(a[l]) > 0x1p-1000 && fabs(a[l]) < 0x1p1000)
            check(fabs(r[l] * a[l] - 1.0) <= 0x1p-14, "rcp14_pd", l, r[l], a[l]);
    /* masked: the source lane where the bit is clear */
    s = _mm512_mask_mov_pd(vc, k, va);
    store8(r, s);
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? a[l] : c[l];
    same8("mask_mov_pd", r, w);
    store8(r, _mm512_mask_min_pd(vc, k, va, vb));
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? x86_min(a[l], b[l]) : c[l];
    same8("mask_min_pd", r, w);
    store8(r, _mm512_mask_max_pd(vc, k, va, vb));
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? x86_max(a[l], b[l]) : c[l];
    same8("mask_max_pd", r, w);
    store8(r, _mm512_mask_add_pd(vc, k, va, vb));
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? a[l] + b[l] : c[l];
    same8("mask_add_pd", r, w);
    /* the compares: _OQ is false where either is NaN */
    {
        unsigned want[6] = {0, 0, 0, 0, 0, 0}, got[6];
        got[0] = _mm512_cmp_pd_mask(va, vb, _CMP_LT_OQ);
        got[1] = _mm512_cmp_pd_mask(va, vb, _CMP_LE_OQ);
        got[2] = _mm512_cmp_pd_mask(va, vb, _CMP_GT_OQ);
        got[3] = _mm512_cmp_pd_mask(va, vb, _CMP_GE_OQ);
        got[4] = _mm512_cmp_pd_mask(va, vb, _CMP_EQ_OQ);
        got[5] = _mm512_mask_cmp_pd_mask(k, va, vb, _CMP_NEQ_OQ);
        for (l = 0; l < 8; l++) {
            const int ord = a[l] == a[l] && b[l] == b[l];
            want[0] |= (unsigned)(ord && a[l] < b[l]) << l;
            want[1] |= (unsigned)(ord && a[l] <= b[l]) << l;
            want[2] |= (unsigned)(ord && a[l] > b[l]) << l;
            want[3] |= (unsigned)(ord && a[l] >= b[l]) << l;
            want[4] |= (unsigned)(ord && a[l] == b[l]) << l;
            want[5] |= (unsigned)(((k >> l) & 1u) && ord && a[l] != b[l]) << l;
        }
        for (l = 0; l < 6; l++)
            check(got[l] == want[l], "cmp_pd_mask", l, (double)got[l], (double)want[l]);
    }
    /* ROUNDPD's modes, as the kernel passes them */
    store8(r, _mm512_roundscale_pd(va, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
    for (l = 0; l < 8; l++)
        w[l] = nearbyint(a[l]);
    same8("roundscale nearest", r, w);
    store8(r, _mm512_roundscale_pd(va, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
    for (l = 0; l < 8; l++)
        w[l] = floor(a[l]);
    same8("roundscale floor", r, w);
    store8(r, _mm512_roundscale_pd(va, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
    for (l = 0; l < 8; l++)
        w[l] = ceil(a[l]);
    same8("roundscale ceil", r, w);
    store8(r, _mm512_roundscale_pd(va, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC));
    for (l = 0; l < 8; l++)
        w[l] = trunc(a[l]);
    same8("roundscale trunc", r, w);
    /* GCC's trees: halves (hi op lo), quarters (hi op lo), pair ([0] op [1]) */
    {
        double m4[4], m2[2], want, got;
        for (l = 0; l < 4; l++)
            m4[l] = x86_min(a[l + 4], a[l]);
        m2[0] = x86_min(m4[2], m4[0]);
        m2[1] = x86_min(m4[3], m4[1]);
        want = x86_min(m2[0], m2[1]);
        got = _mm512_reduce_min_pd(va);
        check(bits(got) == bits(want) || (got != got && want != want), "reduce_min_pd", 0, got,
              want);
        for (l = 0; l < 8; l++)
            w[l] = (k >> l) & 1u ? a[l] : INFINITY;
        for (l = 0; l < 4; l++)
            m4[l] = x86_min(w[l + 4], w[l]);
        m2[0] = x86_min(m4[2], m4[0]);
        m2[1] = x86_min(m4[3], m4[1]);
        want = x86_min(m2[0], m2[1]);
        got = _mm512_mask_reduce_min_pd(k, va);
        check(bits(got) == bits(want) || (got != got && want != want), "mask_reduce_min_pd", 0,
              got, want);
        for (l = 0; l < 8; l++)
            w[l] = (k >> l) & 1u ? a[l] : -INFINITY;
        for (l = 0; l < 4; l++)
            m4[l] = x86_max(w[l + 4], w[l]);
        m2[0] = x86_max(m4[2], m4[0]);
        m2[1] = x86_max(m4[3], m4[1]);
        want = x86_max(m2[0], m2[1]);
        got = _mm512_mask_reduce_max_pd(k, va);
        check(bits(got) == bits(want) || (got != got && want != want), "mask_reduce_max_pd", 0,
              got, want);
        for (l = 0; l < 8; l++)
            w[l] = (k >> l) & 1u ? a[l] : 0.0;
        for (l = 0; l < 4; l++)
            m4[l] = w[l + 4] + w[l];
        m2[0] = m4[2] + m4[0];
        m2[1] = m4[3] + m4[1];
        want = m2[0] + m2[1];
        got = _mm512_mask_reduce_add_pd(k, va);
        check(bits(got) == bits(want) || (got != got && want != want), "mask_reduce_add_pd", 0,
              got, want);
    }
}

T static void conversions(void)
{
    double a[8], r[8], w[8];
    int32_t i32[8], g32[8];
    int64_t i64[8], g64[8];
    e8d va;
    e8i vi;
    __m256i v32;
    int l;
    for (l = 0; l < 8; l++)
        a[l] = any_double();
    load8(&va, a);
    /* CVTTPD2DQ: truncation, 0x80000000 for NaN and out of range */
    v32 = _mm512_cvttpd_epi32(va);
    memcpy(g32, &v32, 32);
    for (l = 0; l < 8; l++) {
        const int32_t want = a[l] > -2147483649.0 && a[l] < 2147483648.0
                                 ? (int32_t)a[l]
                                 : INT32_MIN;
        check(g32[l] == want, "cvttpd_epi32", l, a[l], (double)g32[l]);
    }
    /* the int64 conversions, exact below 2^51 */
    for (l = 0; l < 8; l++)
        a[l] = (next() % 2 ? 1.0 : -1.0) * ldexp((double)(next() >> 11), -(int)(next() % 60)) *
               0x1p-2;
    load8(&va, a);
    vi = _mm512_cvttpd_epi64(va);
    store8i(g64, vi);
    for (l = 0; l < 8; l++)
        check(g64[l] == (int64_t)a[l], "cvttpd_epi64", l, a[l], (double)g64[l]);
    for (l = 0; l < 8; l++)
        i64[l] = (int64_t)(next() % (1ull << 51)) * (next() % 2 ? 1 : -1);
    load8i(&vi, i64);
    store8(r, _mm512_cvtepi64_pd(vi));
    for (l = 0; l < 8; l++)
        w[l] = (double)i64[l];
    same8("cvtepi64_pd", r, w);
    for (l = 0; l < 8; l++)
        i32[l] = (int32_t)next();
    memcpy(&v32, i32, 32);
    store8(r, _mm512_cvtepi32_pd(v32));
    for (l = 0; l < 8; l++)
        w[l] = (double)i32[l];
    same8("cvtepi32_pd", r, w);
    store8i(g64, _mm512_cvtepi32_epi64(v32));
    for (l = 0; l < 8; l++)
        check(g64[l] == (int64_t)i32[l], "cvtepi32_epi64", l, (double)i32[l], (double)g64[l]);
}

T static void int64s(void)
{
    int64_t a[8], b[8], c[8], g[8];
    e8i va, vb, vc;
    const unsigned k = (unsigned)(next() & 255u);
    unsigned got[7], want[7] = {0, 0, 0, 0, 0, 0, 0};
    int l;
    for (l = 0; l < 8; l++) {
        /* few distinct values, so that equal lanes occur, and both signs */
        a[l] = (int64_t)(next() % 5) - 2 + (next() % 4 == 0 ? INT64_MIN / 2 : 0);
        b[l] = (int64_t)(next() % 5) - 2;
        c[l] = (int64_t)next();
    }
    load8i(&va, a);
    load8i(&vb, b);
    load8i(&vc, c);
    store8i(g, _mm512_add_epi64(va, vb));
    for (l = 0; l < 8; l++)
        check(g[l] == (int64_t)((uint64_t)a[l] + (uint64_t)b[l]), "add_epi64", l, 0, 0);
    store8i(g, _mm512_sub_epi64(va, vb));
    for (l = 0; l < 8; l++)
        check(g[l] == (int64_t)((uint64_t)a[l] - (uint64_t)b[l]), "sub_epi64", l, 0, 0);
    store8i(g, _mm512_mask_blend_epi64(k, va, vb));
    for (l = 0; l < 8; l++)
        check(g[l] == ((k >> l) & 1u ? b[l] : a[l]), "mask_blend_epi64", l, 0, 0);
    store8i(g, _mm512_maskz_mov_epi64(k, va));
    for (l = 0; l < 8; l++)
        check(g[l] == ((k >> l) & 1u ? a[l] : 0), "maskz_mov_epi64", l, 0, 0);
    store8i(g, _mm512_mask_sub_epi64(vc, k, va, vb));
    for (l = 0; l < 8; l++)
        check(g[l] == ((k >> l) & 1u ? (int64_t)((uint64_t)a[l] - (uint64_t)b[l]) : c[l]),
              "mask_sub_epi64", l, 0, 0);
    store8i(g, _mm512_mask_add_epi64(vc, k, va, vb));
    for (l = 0; l < 8; l++)
        check(g[l] == ((k >> l) & 1u ? (int64_t)((uint64_t)a[l] + (uint64_t)b[l]) : c[l]),
              "mask_add_epi64", l, 0, 0);
    got[0] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_EQ);
    got[1] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_LT);
    got[2] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_LE);
    got[3] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_NE);
    got[4] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_NLT);
    got[5] = _mm512_cmp_epi64_mask(va, vb, _MM_CMPINT_NLE);
    got[6] = _mm512_mask_cmp_epu64_mask(k, va, vb, _MM_CMPINT_LE);
    for (l = 0; l < 8; l++) {
        want[0] |= (unsigned)(a[l] == b[l]) << l;
        want[1] |= (unsigned)(a[l] < b[l]) << l;
        want[2] |= (unsigned)(a[l] <= b[l]) << l;
        want[3] |= (unsigned)(a[l] != b[l]) << l;
        want[4] |= (unsigned)(a[l] >= b[l]) << l;
        want[5] |= (unsigned)(a[l] > b[l]) << l;
        want[6] |= (unsigned)(((k >> l) & 1u) && (uint64_t)a[l] <= (uint64_t)b[l]) << l;
    }
    for (l = 0; l < 7; l++)
        check(got[l] == want[l], "cmp_epi64_mask", l, (double)got[l], (double)want[l]);
}

/* masked memory: masked-off lanes sit on a page with no access */
T static void memory(double *guard_d, int32_t *guard_i)
{
    const unsigned k = (unsigned)(next() & 255u);
    double src[8], r[8], w[8], tab[64];
    int64_t idx[8];
    int32_t i32[8], o32[8], t32[8];
    e8d vs;
    e8i vi;
    __m256i v32;
    int l;
    for (l = 0; l < 64; l++)
        tab[l] = any_double();
    for (l = 0; l < 8; l++) {
        src[l] = any_double();
        /* in-mask lanes read tab; the others an index far out of it */
        idx[l] = (k >> l) & 1u ? (int64_t)(next() % 64) : (int64_t)1 << 40;
        i32[l] = (k >> l) & 1u ? (int32_t)(next() % 64) : INT32_MAX;
    }
    load8(&vs, src);
    load8i(&vi, idx);
    store8(r, _mm512_mask_i64gather_pd(vs, k, vi, tab, 8));
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? tab[idx[l]] : src[l];
    same8("mask_i64gather_pd", r, w);
    memcpy(&v32, i32, 32);
    store8(r, _mm512_mask_i32gather_pd(vs, k, v32, tab, 8));
    for (l = 0; l < 8; l++)
        w[l] = (k >> l) & 1u ? tab[i32[l]] : src[l];
    same8("mask_i32gather_pd", r, w);
    {
        /* the pair gather (a cell's two corners): tab[idx] and tab[idx + 1]
         * in the lanes of k, src in the others, whose indices lie far out */
        e8d lo, hi;
        double r2[8], w2[8];
        for (l = 0; l < 8; l++)
            idx[l] = (k >> l) & 1u ? (int64_t)(next() % 63) : (int64_t)1 << 40;
        load8i(&vi, idx);
        e8_gather_pair(vs, k, vi, tab, &lo, &hi);
        store8(r, lo);
        store8(r2, hi);
        for (l = 0; l < 8; l++) {
            w[l] = (k >> l) & 1u ? tab[idx[l]] : src[l];
            w2[l] = (k >> l) & 1u ? tab[idx[l] + 1] : src[l];
        }
        same8("gather_pair lo", r, w);
        same8("gather_pair hi", r2, w2);
    }
    /* loads and stores whose masked-off lanes lie on the guard page:
     * the first popcount-free run of lanes in k only */
    {
        int n = 0;
        unsigned m;
        while (n < 8 && ((k >> n) & 1u))
            n++;
        m = (1u << n) - 1u;
        for (l = 0; l < n; l++) {
            guard_d[l - n] = tab[l];
            guard_i[l - n] = (int32_t)l + 7;
        }
        store8(r, _mm512_maskz_loadu_pd(m, guard_d - n));
        for (l = 0; l < 8; l++)
            w[l] = l < n ? tab[l] : 0.0;
        same8("maskz_loadu_pd", r, w);
        store8(r, _mm512_mask_loadu_pd(vs, m, guard_d - n));
        for (l = 0; l < 8; l++)
            w[l] = l < n ? tab[l] : src[l];
        same8("mask_loadu_pd", r, w);
        _mm512_mask_storeu_pd(guard_d - n, m, vs);
        for (l = 0; l < n; l++)
            check(bits(guard_d[l - n]) == bits(src[l]), "mask_storeu_pd", l, guard_d[l - n],
                  src[l]);
        v32 = _mm512_castsi512_si256(_mm512_maskz_loadu_epi32(m, guard_i - n));
        memcpy(o32, &v32, 32);
        for (l = 0; l < 8; l++)
            check(o32[l] == (l < n ? (int32_t)l + 7 : 0), "maskz_loadu_epi32", l, 0, 0);
        for (l = 0; l < 8; l++)
            t32[l] = (int32_t)next();
        memcpy(&v32, t32, 32);
        _mm512_mask_storeu_epi32(guard_i - n, m, _mm512_castsi256_si512(v32));
        for (l = 0; l < n; l++)
            check(guard_i[l - n] == t32[l], "mask_storeu_epi32", l, 0, 0);
    }
    /* the epi32 compares on the low eight lanes */
    {
        unsigned eq = 0, le = 0, geq, gle;
        for (l = 0; l < 8; l++) {
            i32[l] = (int32_t)(next() % 5) - 2;
            t32[l] = (int32_t)(next() % 5) - 2;
            eq |= (unsigned)(((k >> l) & 1u) && i32[l] == t32[l]) << l;
            le |= (unsigned)(((k >> l) & 1u) && i32[l] <= t32[l]) << l;
        }
        memcpy(&v32, i32, 32);
        {
            __m256i w32;
            memcpy(&w32, t32, 32);
            geq = _mm512_mask_cmpeq_epi32_mask((__mmask16)k, _mm512_castsi256_si512(v32),
                                               _mm512_castsi256_si512(w32));
            gle = _mm512_mask_cmp_epi32_mask((__mmask16)k, _mm512_castsi256_si512(v32),
                                             _mm512_castsi256_si512(w32), _MM_CMPINT_LE);
        }
        check(geq == eq, "mask_cmpeq_epi32_mask", 0, (double)geq, (double)eq);
        check(gle == le, "mask_cmp_epi32_mask", 0, (double)gle, (double)le);
    }
}

int main(void)
{
    long page = sysconf(_SC_PAGESIZE);
    unsigned char *map;
    int round, nround;
    if (!kern_isa_runs(KERN_ISA_AVX2)) {
        fprintf(stderr, "emulation: no AVX2 and FMA here: not run\n");
        return 77;
    }
    /* two pages of doubles and two of int32, each pair's second with no
     * access: a masked-off lane that touched memory would fault */
    map = mmap(NULL, (size_t)page * 4, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
               -1, 0);
    if (map == MAP_FAILED || mprotect(map + page, (size_t)page, PROT_NONE) != 0 ||
        mprotect(map + 3 * page, (size_t)page, PROT_NONE) != 0) {
        perror("emulation: mmap");
        return 99;
    }
    {
        /* a tenth under valgrind (JDT_TEST_QUICK), where memory errors
         * are sought */
        const char *e = getenv("JDT_TEST_QUICK");
        nround = e && *e ? 20000 : 200000;
    }
    for (round = 0; round < nround; round++) {
        arith();
        conversions();
        int64s();
        memory((double *)(map + page), (int32_t *)(map + 3 * page));
    }
    munmap(map, (size_t)page * 4);
    fprintf(stderr, "emulation: %d rounds of every emulated intrinsic, %d mismatches\n",
            nround, fails);
    return fails ? 1 : 0;
}
#else
int main(void)
{
    fprintf(stderr, "emulation: no AVX2 kernel in this build: not run\n");
    return 77;
}
#endif
