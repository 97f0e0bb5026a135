/*
 * kernel_avx512.c - the scans for x86-64 CPUs with AVX-512F and
 * AVX-512DQ: kern_scan (eight controls of one node a vector, the argmin
 * fused into the loop) and kern_rows (eight nodes a vector, a lane a
 * node, bounded by the band tables or by the run search).
 *
 * Invariants (on top of kernel.c's):
 *  - Each lane computes the portable kernel's C expressions with the same
 *    IEEE operations (no FMA), so the costs are the same bits.
 *  - Lanes outside the box, and lanes past hi, read nothing of theirs: the
 *    gathers are masked (the builds with gathers as loads, this file's
 *    JDT_KERNEL_SCALAR_GATHER and the AVX2 one, read the table's first
 *    element there, and the first two for a bilinear cell's pair in
 *    gather_pair), and such lanes hold +inf, which never wins.
 *  - Per lane the strict < keeps the first (lowest u) of equal costs (in a
 *    pruned scan, whose chunks come out of order, equal costs keep the
 *    lower index explicitly); the final reduction takes the lowest index
 *    among the lanes that hold the minimum, so the result is the lowest u
 *    of the whole interval.
 *  - Pruning (kern_grid.W set) skips only chunks whose every cost is
 *    provably > a cost already found (survivors()), so it never changes
 *    the minimum or which u of equal costs wins; kern_rows' bounds (the
 *    band bound, the run search) drop only controls whose every cost is
 *    provably > a cost found at a real control.
 *  - Built only where the compiler supports the target attribute; chosen
 *    at run time by kern_isa() (kernel.c) from the CPU's feature bits.
 */
#include "internal.h"

#if defined(JDT_HAVE_AVX512_KERNEL) || defined(JDT_KERNEL_ON_AVX2)
#include <immintrin.h>
#include <string.h>

/* kernel_avx2.c includes this file with the intrinsics on AVX2
 * (avx512_on_avx2.h), its own TGT and the entry points renamed */
#if !defined(JDT_KERNEL_ON_AVX2)
#define TGT __attribute__((target("avx512f,avx512dq,avx2")))
#endif

/* kernel_avx512sg.c includes this file with JDT_KERNEL_SCALAR_GATHER:
 * each gather as eight loads.  On AMD's Zen 4 VGATHER holds up what
 * follows it (one machine: some 40% of a nearest solve's samples fell
 * on the two instructions after the walk's and the first cost's
 * gathers); the loads give the same bits.  As avx512_on_avx2.h's
 * gathers, masked-off lanes read base[0] (every base the kernel passes
 * is a table's start, or one past it in a table of two or more) and
 * keep src; the scale is 8 at every call. */
#if defined(JDT_KERNEL_SCALAR_GATHER) && !defined(JDT_KERNEL_ON_AVX2)
TGT static inline __attribute__((always_inline)) __m512d sg_gather(__m512d src, __mmask8 m,
                                                                  __m512i idx, const double *b)
{
    /* the indices through memory: one store and eight scalar loads in
     * place of the extracts, which hold the vector pipes.  The empty asm
     * tells the compiler that q may have changed, so that it keeps the
     * loads: without it GCC turns them back into the extracts (vmovq and
     * vpextrq), as it did in every gather of this build until session 17 */
    long long q[8] __attribute__((aligned(64)));
    _mm512_store_si512((void *)q, _mm512_maskz_mov_epi64(m, idx));
    __asm__("" : "+m"(*(long long(*)[8])q));
    {
        const __m128d a0 = _mm_loadh_pd(_mm_load_sd(b + q[0]), b + q[1]);
        const __m128d a1 = _mm_loadh_pd(_mm_load_sd(b + q[2]), b + q[3]);
        const __m128d a2 = _mm_loadh_pd(_mm_load_sd(b + q[4]), b + q[5]);
        const __m128d a3 = _mm_loadh_pd(_mm_load_sd(b + q[6]), b + q[7]);
        const __m256d l = _mm256_insertf128_pd(_mm256_castpd128_pd256(a0), a1, 1);
        const __m256d h = _mm256_insertf128_pd(_mm256_castpd128_pd256(a2), a3, 1);
        return _mm512_mask_mov_pd(src, m, _mm512_insertf64x4(_mm512_castpd256_pd512(l), h, 1));
    }
}
/* the scale checked at compile time: a negative array size where it is not 8 */
#define SG_SCALE8(sc) (0 * sizeof(char[(sc) == 8 ? 1 : -1]))
/* GCC's header defines them as macros without optimisation, Clang's always */
#undef _mm512_mask_i64gather_pd
#undef _mm512_mask_i32gather_pd
#define _mm512_mask_i64gather_pd(src, m, idx, base, sc)                       \
    sg_gather((src), (m), (idx), (base) + SG_SCALE8(sc))
#define _mm512_mask_i32gather_pd(src, m, idx, base, sc)                       \
    sg_gather((src), (m), _mm512_cvtepi32_epi64(idx), (base) + SG_SCALE8(sc))
#endif

/* -Dkernel_profile=true (JDT_KERN_PROFILE; tools/bench --split): the
 * phases of kern_rows_avx512 timed by the time-stamp counter, and what
 * its bounds leave, summed over the threads and printed to stderr at
 * exit as "jdt-profile KEY VALUE" lines.  Each phase costs two counter
 * reads (some tens of ticks, reported as timer_pair_ticks).  Off by
 * default: the macros below are then empty. */
#if defined(JDT_KERN_PROFILE)
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <x86intrin.h>
#define KP_PHASES(X) X(prep) X(walk) X(post) X(band) X(scan) X(rows)
#define KP_COUNTS(X)                                                          \
    X(rows_n) X(rows_runs) X(vectors) X(vectors_runs) X(lanes) X(lanes_runs) X(steps)       \
    X(vectors_scanned) X(lanes_scanned) X(controls_scanned) X(lanes_one)      \
    X(runs_tested) X(runs_kept) X(lane_steps) X(reach_b0) X(reach_best) X(reach_lanes)
#define KP_ENUM(n) KP_##n,
enum { KP_PHASES(KP_ENUM) KP_NT };
enum { KP_COUNTS(KP_ENUM) KP_NC };
typedef struct kprof {
    unsigned long long t[KP_NT], n[KP_NC];
} kprof;
/* initial-exec: a plain offset from the thread pointer, not a call a read */
static __thread kprof kp_local __attribute__((tls_model("initial-exec")));
static kprof kp_total;
static unsigned long long kp_start;
#define KP_NOW(v) const unsigned long long v = __rdtsc()
#define KP_T(i, a, b) (kp_local.t[KP_##i] += (b) - (a))
#define KP_N(i, x) (kp_local.n[KP_##i] += (unsigned long long)(x))

static void kp_flush(void)
{
    int i;
    for (i = 0; i < KP_NT; i++)
        __atomic_fetch_add(&kp_total.t[i], kp_local.t[i], __ATOMIC_RELAXED);
    for (i = 0; i < KP_NC; i++)
        __atomic_fetch_add(&kp_total.n[i], kp_local.n[i], __ATOMIC_RELAXED);
    memset(&kp_local, 0, sizeof kp_local);
}

/* JDT_PROFILE_REACH=1: also count the first cut's reach (runs_walk);
 * off by default, since its work shifts the phases' ticks */
static int kp_reach;

__attribute__((constructor)) static void kp_init(void)
{
    const char *e = getenv("JDT_PROFILE_REACH");
    kp_start = __rdtsc();
    kp_reach = e && strcmp(e, "1") == 0;
}

__attribute__((destructor)) static void kp_dump(void)
{
    static const char *const tn[] = {
#define KP_NAME(n) #n,
        KP_PHASES(KP_NAME)};
    static const char *const cn[] = {KP_COUNTS(KP_NAME)};
    struct timespec a, b;
    unsigned long long t0, t1, pair = ~0ull;
    int i;
    /* each build of this file (AVX-512, its gathers as loads, AVX2) has
     * its counters: only those that ran print */
    if (kp_total.n[KP_rows_n] == 0)
        return;
    /* the counter's rate over 50 ms of CLOCK_MONOTONIC, and the least
     * cost of a pair of reads */
    clock_gettime(CLOCK_MONOTONIC, &a);
    t0 = __rdtsc();
    do
        clock_gettime(CLOCK_MONOTONIC, &b);
    while ((double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec) < 0.05);
    t1 = __rdtsc();
    for (i = 0; i < 100000; i++) {
        const unsigned long long x = __rdtsc(), y = __rdtsc();
        pair = y - x < pair ? y - x : pair;
    }
    fprintf(stderr, "jdt-profile tsc_hz %.6g\n",
            (double)(t1 - t0) / ((double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec)));
    fprintf(stderr, "jdt-profile timer_pair_ticks %llu\n", pair);
    fprintf(stderr, "jdt-profile process_ticks %llu\n", t0 - kp_start);
    for (i = 0; i < KP_NT; i++)
        fprintf(stderr, "jdt-profile ticks_%s %llu\n", tn[i], kp_total.t[i]);
    for (i = 0; i < KP_NC; i++)
        fprintf(stderr, "jdt-profile %s %llu\n", cn[i], kp_total.n[i]);
}
#else
#define KP_NOW(v)
#define KP_T(i, a, b) ((void)0)
#define KP_N(i, x) ((void)0)
#endif
/* the scan's pieces are inlined into each entry point, so that the node's
 * broadcasts and the running minima stay in registers */
#define INL static inline __attribute__((always_inline))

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

/* alpha and the successor (th2, w2) of controls t: the one sequence of
 * operations that the chunks and their bounds (survivors()) share. */
TGT INL __m512d step(__m512d t, const bcast *c, __m512d *th2, __m512d *w2)
{
    const __m512d alpha = _mm512_mul_pd(_mm512_sub_pd(t, c->a0), c->ia1);
    *th2 = _mm512_add_pd(c->thw, _mm512_mul_pd(alpha, c->h2));
    *w2 = _mm512_add_pd(c->w, _mm512_mul_pd(alpha, c->dt));
    return alpha;
}

/* P(alpha) = q0 + alpha (q1 + alpha q2) */
TGT INL __m512d crit(__m512d alpha, const bcast *c)
{
    return _mm512_add_pd(
        c->q0, _mm512_mul_pd(alpha, _mm512_add_pd(c->q1, _mm512_mul_pd(alpha, c->q2))));
}

/* Eight controls t (lanes in m): P and the successor (th2, w2);
 * returns the lanes of m whose successor lies in the box (all of m if
 * boxed). */
TGT INL __mmask8 lanes(__m512d t, __mmask8 m, const bcast *c,
                       __m512d *P, __m512d *th2, __m512d *w2, int boxed)
{
    const __m512d alpha = step(t, c, th2, w2);
    __mmask8 in = m;
    *P = crit(alpha, c);
    if (boxed) /* the caller knows every lane of m is in the box */
        return in;
    in = _mm512_mask_cmp_pd_mask(in, *th2, c->thmin, _CMP_GE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *th2, c->thmax, _CMP_LE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *w2, c->wmin, _CMP_GE_OQ);
    in = _mm512_mask_cmp_pd_mask(in, *w2, c->wmax, _CMP_LE_OQ);
    return in;
}

/* The lanes of controls u..u+7 that are <= hi. */
TGT INL __mmask8 tail(int32_t u, int32_t hi)
{
    const int32_t left = hi - u + 1;
    return left >= 8 ? (__mmask8)0xff : (__mmask8)((1u << left) - 1u);
}

/* Per lane, keep the lower cost and its index.  In increasing u (any = 0)
 * the strict < keeps the first of equal costs; in any order (any = 1) equal
 * costs keep the lower index explicitly. */
TGT INL void keep_min(__m512d cost, __m512d uvec, __m512d *vmin,
                      __m512d *vidx, int any)
{
    const __mmask8 lt = _mm512_cmp_pd_mask(cost, *vmin, _CMP_LT_OQ) |
                        (any ? _mm512_cmp_pd_mask(cost, *vmin, _CMP_EQ_OQ) &
                                   _mm512_cmp_pd_mask(uvec, *vidx, _CMP_LT_OQ)
                             : (__mmask8)0);
    *vmin = _mm512_mask_mov_pd(*vmin, lt, cost);
    *vidx = _mm512_mask_mov_pd(*vidx, lt, uvec);
}

/* Everything a scan shares: the node and grid, broadcast. */
typedef struct scan {
    bcast c;
    __m512d ihth, ihw, inf, half, one, zero, iota;
    __m256i nw, ilim, jlim; /* nearest: n - 1; bilinear: n - 2 */
    __m512d nwd, ilimd, jlimd; /* the same as doubles */
    __m512d ilimd1; /* nth, as a double */
    __m512i nwq;
    /* kern_rows: the row's reciprocals for its bounds, and tau3 = tau0 +
     * u hu (the bits of K->tau) */
    __m512d idt, iq2, a1, tau0, hu;
    /* rows_load's own intervals (R->lo NULL): 1 / (dt^2 / 2), the row's
     * controls per alpha, and the last control */
    __m512d ih2, iA1, top;
    const double *tau, *V;
    int32_t hi;
} scan;

/* Lookup index of positions x in the box on one axis: the nearest node
 * or the cell (clamped to lim = n - 2), with the position (x - min) / step
 * in *pos; the chunks and their bounds share it.  In the box the position
 * is in [0, n - 1] up to rounding, so the nearest node is at most n - 1
 * and the cell at least 0 without a clamp (lanes outside the box are
 * never read). */
TGT INL __m256i axis_index(__m512d x, __m512d min, __m512d ih, __m256i lim,
                           int nearest, const scan *s, __m512d *pos)
{
    __m256i i;
    *pos = _mm512_mul_pd(_mm512_sub_pd(x, min), ih);
    if (nearest)
        return _mm512_cvttpd_epi32(_mm512_add_pd(*pos, s->half));
    i = _mm512_cvttpd_epi32(*pos);
    return _mm256_min_epi32(i, lim);
}

/* The costs of controls t (lanes in m), nearest node: +inf in the lanes
 * outside m or the box.  The node index i nw + j is formed in doubles
 * (exact integers) from the same truncations as axis_index. */
TGT INL __m512d cost_nearest(const scan *s, __m512d t, __mmask8 m, int boxed)
{
    __m512d P, th2, w2, v, fi, fj;
    const __mmask8 in = lanes(t, m, &s->c, &P, &th2, &w2, boxed);
    /* in-box lanes: x >= min, so the position is >= 0 */
    fi = _mm512_roundscale_pd(
        _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(th2, s->c.thmin), s->ihth), s->half),
        _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    fj = _mm512_roundscale_pd(
        _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(w2, s->c.wmin), s->ihw), s->half),
        _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    v = _mm512_mask_i64gather_pd(
        s->inf, in, _mm512_cvttpd_epi64(_mm512_add_pd(_mm512_mul_pd(fi, s->nwd), fj)), s->V, 8);
    return _mm512_mask_add_pd(s->inf, in, _mm512_mul_pd(s->c.dt, P), v);
}

/* lookup_blend(r0, r1, f) lane-wise, as selects */
TGT INL __m512d blend(__m512d r0, __m512d r1, __m512d f, const scan *s)
{
    __m512d a = _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(s->one, f), r0),
                              _mm512_mul_pd(f, r1));
    a = _mm512_mask_mov_pd(a, _mm512_cmp_pd_mask(f, s->one, _CMP_GE_OQ), r1);
    return _mm512_mask_mov_pd(a, _mm512_cmp_pd_mask(f, s->zero, _CMP_LE_OQ), r0);
}

/* b[idx] into *lo and b[idx + 1] into *hi in the lanes of m, src
 * elsewhere: a bilinear cell's two corners on one theta3 node.  With
 * the gathers as loads (JDT_KERNEL_SCALAR_GATHER) each lane's pair is
 * one 16-byte load, and two unpacks sort them into lanes; masked-off
 * lanes read b[0] and b[1] (every table this reads holds two or more) */
TGT INL void gather_pair(__m512d src, __mmask8 m, __m512i idx, const double *b,
                         __m512d *lo, __m512d *hi)
{
#if defined(JDT_KERNEL_SCALAR_GATHER) && !defined(JDT_KERNEL_ON_AVX2)
    long long q[8] __attribute__((aligned(64)));
    __m512d x, y;
    /* no asm here (sg_gather's): GCC forms these indices by extracts,
     * which measured no slower in bilinear mode than the loads */
    _mm512_store_si512((void *)q, _mm512_maskz_mov_epi64(m, idx));
    /* x holds the pairs of the even lanes, y those of the odd lanes */
    x = _mm512_castpd128_pd512(_mm_loadu_pd(b + q[0]));
    y = _mm512_castpd128_pd512(_mm_loadu_pd(b + q[1]));
    x = _mm512_insertf64x2(x, _mm_loadu_pd(b + q[2]), 1);
    y = _mm512_insertf64x2(y, _mm_loadu_pd(b + q[3]), 1);
    x = _mm512_insertf64x2(x, _mm_loadu_pd(b + q[4]), 2);
    y = _mm512_insertf64x2(y, _mm_loadu_pd(b + q[5]), 2);
    x = _mm512_insertf64x2(x, _mm_loadu_pd(b + q[6]), 3);
    y = _mm512_insertf64x2(y, _mm_loadu_pd(b + q[7]), 3);
    *lo = _mm512_mask_mov_pd(src, m, _mm512_unpacklo_pd(x, y));
    *hi = _mm512_mask_mov_pd(src, m, _mm512_unpackhi_pd(x, y));
#elif defined(JDT_KERNEL_ON_AVX2)
    /* avx512_on_avx2.h: the same on each half, without -DE8_HW_GATHER */
    e8_gather_pair(src, m, idx, b, lo, hi);
#else
    *lo = _mm512_mask_i64gather_pd(src, m, idx, b, 8);
    *hi = _mm512_mask_i64gather_pd(src, m, idx, b + 1, 8);
#endif
}

/* The same with the bilinear lookup: the cell (trunc, at most n - 2) and
 * the weights as axis_index and lookup_blend, the index in doubles. */
TGT INL __m512d cost_bilinear(const scan *s, __m512d t, __mmask8 m, int boxed)
{
    __m512d P, th2, w2, ux, uy, fi, fj, fx, fy, r00, r01, r10, r11, v;
    __m512i o, o1;
    const __mmask8 in = lanes(t, m, &s->c, &P, &th2, &w2, boxed);
    ux = _mm512_mul_pd(_mm512_sub_pd(th2, s->c.thmin), s->ihth);
    uy = _mm512_mul_pd(_mm512_sub_pd(w2, s->c.wmin), s->ihw);
    fi = _mm512_min_pd(_mm512_roundscale_pd(ux, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), s->ilimd);
    fj = _mm512_min_pd(_mm512_roundscale_pd(uy, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), s->jlimd);
    /* in the box ux >= fi, so the weight is >= 0 */
    fx = _mm512_min_pd(_mm512_sub_pd(ux, fi), s->one);
    fy = _mm512_min_pd(_mm512_sub_pd(uy, fj), s->one);
    o = _mm512_cvttpd_epi64(_mm512_add_pd(_mm512_mul_pd(fi, s->nwd), fj));
    o1 = _mm512_add_epi64(o, s->nwq);
    gather_pair(s->zero, in, o, s->V, &r00, &r01);
    gather_pair(s->zero, in, o1, s->V, &r10, &r11);
    v = blend(blend(r00, r01, fy, s), blend(r10, r11, fy, s), fx, s);
    return _mm512_mask_add_pd(s->inf, in, _mm512_mul_pd(s->c.dt, P), v);
}

/* The costs of controls t in either lookup (nearest is a constant at
 * every call, so each loop gets its own lookup inlined). */
TGT INL __m512d cost_of(const scan *s, __m512d t, __mmask8 m, int nearest, int boxed)
{
    return nearest ? cost_nearest(s, t, m, boxed) : cost_bilinear(s, t, m, boxed);
}

/* Controls u..min(u+7, hi): the costs into the running per-lane minimum. */
TGT INL void chunk(const scan *s, int32_t u, int nearest, __m512d *vmin,
                   __m512d *vidx, int any)
{
    const __mmask8 m = tail(u, s->hi);
    keep_min(cost_of(s, _mm512_maskz_loadu_pd(m, s->tau + u), m, nearest, 0),
             _mm512_add_pd(_mm512_set1_pd((double)u), s->iota), vmin, vidx, any);
}

/* Exact pruning of whole chunks: for the chunks c0..c0+7 (of nch, chunk c
 * holding controls lo + 8c .. min(lo + 8c + 7, hi)), the mask of those
 * that could still hold a cost <= best.  Positions and alphas are
 * monotone in u (every operation of step() and axis_index() is, and the
 * chunks use the same ones), so a chunk's successors
 * lie between those of its end controls, clamped into the box; if they
 * span at most two indices on each axis, every value they read lies in
 * one window of W, so V >= W there.  P is convex with its vertex at av, so
 * over the chunk's alphas it is >= P at av clamped into their range.
 * The relative margins (1e-12) are far above the rounding error of these
 * few operations and of the lanes' own (about 1e-15), so a pruned chunk's
 * every cost is > best: pruning never drops a tie. */
TGT static __mmask8 survivors(const kern_grid *K, const scan *s, int32_t lo,
                              int32_t c0, int32_t nch, double av, double best)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    const int win = KERN_WIN(K->interp);
    const __m256i cidx = _mm256_add_epi32(_mm256_set1_epi32(c0),
                                          _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    const __mmask8 valid = tail(c0, nch - 1);
    const __m256i first = _mm256_add_epi32(_mm256_set1_epi32(lo),
                                           _mm256_slli_epi32(cidx, 3));
    const __m256i last = _mm256_min_epi32(_mm256_add_epi32(first, _mm256_set1_epi32(7)),
                                          _mm256_set1_epi32(s->hi));
    const __m512d tf = _mm512_mask_i32gather_pd(s->zero, valid, first, s->tau, 8);
    const __m512d tl = _mm512_mask_i32gather_pd(s->zero, valid, last, s->tau, 8);
    const bcast *c = &s->c;
    __m512d xf, xl, yf, yl, pos;
    const __m512d af = step(tf, c, &xf, &yf), al = step(tl, c, &xl, &yl);
    __m512d amin, amax, ac, A, Pc, mP, dP, Wv, LB;
    __m256i ilo, ihi, jlo, jhi, bad, off;
    __mmask8 ok;
    xf = _mm512_max_pd(_mm512_min_pd(xf, c->thmax), c->thmin);
    xl = _mm512_max_pd(_mm512_min_pd(xl, c->thmax), c->thmin);
    yf = _mm512_max_pd(_mm512_min_pd(yf, c->wmax), c->wmin);
    yl = _mm512_max_pd(_mm512_min_pd(yl, c->wmax), c->wmin);
    ilo = axis_index(_mm512_min_pd(xf, xl), c->thmin, s->ihth, s->ilim, nearest, s, &pos);
    ihi = axis_index(_mm512_max_pd(xf, xl), c->thmin, s->ihth, s->ilim, nearest, s, &pos);
    jlo = axis_index(_mm512_min_pd(yf, yl), c->wmin, s->ihw, s->jlim, nearest, s, &pos);
    jhi = axis_index(_mm512_max_pd(yf, yl), c->wmin, s->ihw, s->jlim, nearest, s, &pos);
    bad = _mm256_or_si256(
        _mm256_cmpgt_epi32(_mm256_sub_epi32(ihi, ilo), _mm256_set1_epi32(1)),
        _mm256_cmpgt_epi32(_mm256_sub_epi32(jhi, jlo), _mm256_set1_epi32(1)));
    ok = (__mmask8)(valid & ~_mm256_movemask_ps(_mm256_castsi256_ps(bad)));
    off = _mm256_add_epi32(
        _mm256_mullo_epi32(_mm256_min_epi32(ilo, _mm256_set1_epi32(K->nth - win)), s->nw),
        _mm256_min_epi32(jlo, _mm256_set1_epi32(K->nw - win)));
    /* chunks without one window: -inf, never pruned */
    Wv = _mm512_mask_i32gather_pd(_mm512_set1_pd(-INFINITY), ok, off, K->W, 8);
    amin = _mm512_min_pd(af, al);
    amax = _mm512_max_pd(af, al);
    ac = _mm512_max_pd(_mm512_min_pd(_mm512_set1_pd(av), amax), amin);
    Pc = crit(ac, c);
    A = _mm512_max_pd(_mm512_abs_pd(amin), _mm512_abs_pd(amax));
    mP = _mm512_mul_pd(_mm512_set1_pd(1e-12),
                       _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(c->q0),
                                                   _mm512_mul_pd(_mm512_abs_pd(c->q1), A)),
                                     _mm512_mul_pd(c->q2, _mm512_mul_pd(A, A))));
    dP = _mm512_mul_pd(c->dt, _mm512_sub_pd(Pc, mP));
    LB = _mm512_sub_pd(_mm512_add_pd(dP, Wv),
                       _mm512_mul_pd(_mm512_set1_pd(1e-12),
                                     _mm512_add_pd(_mm512_abs_pd(dP), _mm512_abs_pd(Wv))));
    /* every value read is +inf where the window is: so is every cost */
    LB = _mm512_mask_mov_pd(LB, _mm512_cmp_pd_mask(Wv, s->inf, _CMP_EQ_OQ), s->inf);
    /* NaN (inf - inf) compares false: kept */
    return (__mmask8)(valid & ~_mm512_mask_cmp_pd_mask(ok, LB, _mm512_set1_pd(best), _CMP_GT_OQ));
}

/* The grid's broadcasts. */
TGT INL void scan_grid(const kern_grid *K, const double *V, scan *s)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    s->c.thmin = _mm512_set1_pd(K->thmin);
    s->c.thmax = _mm512_set1_pd(K->thmax);
    s->c.wmin = _mm512_set1_pd(K->wmin);
    s->c.wmax = _mm512_set1_pd(K->wmax);
    s->c.dt = _mm512_set1_pd(K->dt);
    s->c.h2 = _mm512_set1_pd(K->half_dt2);
    s->ihth = _mm512_set1_pd(K->ihth);
    s->ihw = _mm512_set1_pd(K->ihw);
    s->inf = _mm512_set1_pd(INFINITY);
    s->half = _mm512_set1_pd(0.5);
    s->one = _mm512_set1_pd(1.0);
    s->zero = _mm512_setzero_pd();
    s->iota = _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7);
    s->nw = _mm256_set1_epi32(K->nw);
    s->ilim = _mm256_set1_epi32(K->nth - (nearest ? 1 : 2));
    s->jlim = _mm256_set1_epi32(K->nw - (nearest ? 1 : 2));
    s->nwd = _mm512_set1_pd((double)K->nw);
    s->ilimd = _mm512_set1_pd((double)(K->nth - (nearest ? 1 : 2)));
    s->jlimd = _mm512_set1_pd((double)(K->nw - (nearest ? 1 : 2)));
    s->nwq = _mm512_set1_epi64(K->nw);
    s->ilimd1 = _mm512_set1_pd((double)K->nth);
    s->tau = K->tau;
    s->V = V;
}

/* The broadcasts of one node's scan. */
TGT INL void scan_init(const kern_grid *K, const double *V,
                       const kern_node *nd, int32_t hi, scan *s)
{
    scan_grid(K, V, s);
    s->c.thw = _mm512_set1_pd(nd->th + nd->w * K->dt);
    s->c.w = _mm512_set1_pd(nd->w);
    s->c.a0 = _mm512_set1_pd(nd->a0);
    s->c.ia1 = _mm512_set1_pd(nd->inv_a1);
    s->c.q0 = _mm512_set1_pd(nd->q[0]);
    s->c.q1 = _mm512_set1_pd(nd->q[1]);
    s->c.q2 = _mm512_set1_pd(nd->q[2]);
    s->hi = hi;
}

/* First part of a scan of [lo, hi]: without pruning (no table, P not
 * convex, few chunks, or more than 32) every chunk in order, returning 0;
 * with it the vertex chunk, returning the mask of the other chunks that
 * survive its bound.  The per-lane minima go to *vmin, *vidx. */
TGT INL uint32_t scan_start(const kern_grid *K, const scan *s,
                            const kern_node *nd, int32_t lo, int32_t hi,
                            __m512d *vmin, __m512d *vidx)
{
    const double q0 = nd->q[0], q1 = nd->q[1], q2 = nd->q[2];
    const int32_t nch = (hi - lo) / 8 + 1;
    uint32_t m = 0;
    int32_t u;
    /* the running minima in locals (registers), stored once at the end */
    __m512d lmin = s->inf, lidx = _mm512_set1_pd(-1.0);
    if (!K->W || nch < 3 || nch > 32 || !(q2 > 0.0) || !isfinite(q0 + q1 + q2) ||
        K->nth < KERN_WIN(K->interp) || K->nw < KERN_WIN(K->interp)) {
        if (K->interp == JDT_INTERP_NEAREST)
            for (u = lo; u <= hi; u += 8)
                chunk(s, u, 1, &lmin, &lidx, 0);
        else
            for (u = lo; u <= hi; u += 8)
                chunk(s, u, 0, &lmin, &lidx, 0);
        *vmin = lmin;
        *vidx = lidx;
        return 0;
    }
    {
        /* the chunk of P's vertex first, for a good bound */
        const double av = -q1 / (2.0 * q2);
        const double uv = (av / nd->inv_a1 + nd->a0 - K->tau[0]) * K->ihu;
        const int32_t cv = !(uv > (double)lo) ? 0
                           : !(uv < (double)hi) ? nch - 1
                                                : (int32_t)((uv - (double)lo) / 8.0);
        int32_t c0;
        double b;
        chunk(s, lo + 8 * cv, K->interp == JDT_INTERP_NEAREST, &lmin, &lidx, 1);
        b = _mm512_reduce_min_pd(lmin);
        for (c0 = 0; c0 < nch; c0 += 8)
            m |= (uint32_t)survivors(K, s, lo, c0, nch, av, b) << c0;
        *vmin = lmin;
        *vidx = lidx;
        return m & ~(1u << cv);
    }
}

/* The rest: the surviving chunks in m, then the argmin. */
TGT INL int32_t scan_finish(const kern_grid *K, const scan *s, int32_t lo,
                            uint32_t m, __m512d vmin, __m512d vidx,
                            double *best)
{
    while (m) {
        const int32_t l = (int32_t)__builtin_ctz(m);
        m &= m - 1u;
        chunk(s, lo + 8 * l, K->interp == JDT_INTERP_NEAREST, &vmin, &vidx, 1);
    }
    return reduce(vmin, vidx, best);
}

TGT int32_t kern_scan_avx512(const kern_grid *K, const double *V,
                             const kern_node *nd, int32_t lo, int32_t hi,
                             double *best)
{
    scan s;
    __m512d vmin, vidx;
    uint32_t m;
    scan_init(K, V, nd, hi, &s);
    m = scan_start(K, &s, nd, lo, hi, &vmin, &vidx);
    return scan_finish(K, &s, lo, m, vmin, vidx, best);
}

/* n nodes in two passes: every node's vertex chunk and bounds, then every
 * node's surviving chunks.  The same chunks and results as n calls of
 * kern_scan_avx512, but no branch waits on a node's own bound. */
TGT void kern_scan_batch_avx512(const kern_grid *K, const double *V,
                                const kern_node *nd, const int32_t *lo,
                                const int32_t *hi, int32_t n, double *best,
                                int32_t *arg, double *work, uint32_t *mask)
{
    scan s;
    int32_t t;
    for (t = 0; t < n; t++) {
        __m512d vmin, vidx;
        scan_init(K, V, &nd[t], hi[t], &s);
        mask[t] = scan_start(K, &s, &nd[t], lo[t], hi[t], &vmin, &vidx);
        _mm512_storeu_pd(work + 16 * (size_t)t, vmin);
        _mm512_storeu_pd(work + 16 * (size_t)t + 8, vidx);
    }
    for (t = 0; t < n; t++) {
        scan_init(K, V, &nd[t], hi[t], &s);
        arg[t] = scan_finish(K, &s, lo[t], mask[t],
                             _mm512_loadu_pd(work + 16 * (size_t)t),
                             _mm512_loadu_pd(work + 16 * (size_t)t + 8), &best[t]);
    }
}
/* kern_min: eight running minima a vector, the tail masked (+inf). */
TGT double kern_min_avx512(const double *v, int32_t n)
{
    __m512d m = _mm512_set1_pd(INFINITY);
    int32_t q;
    for (q = 0; q < n; q += 8)
        m = _mm512_min_pd(_mm512_mask_loadu_pd(m, tail(q, n - 1), v + q), m);
    return _mm512_reduce_min_pd(m);
}

/* ---- kern_rows: a lane a node ---- */

/* tau3 of controls u (integral doubles): K->tau[u], bit for bit (dp.c
 * and the tests build the table as tau[0] + u step). */
TGT INL __m512d tau_of(const scan *s, __m512d u)
{
    return _mm512_add_pd(s->tau0, _mm512_mul_pd(u, s->hu));
}

/* The position of control t's successor, clamped into the box, as
 * lookup indices (i, j); alpha comes back. */
TGT INL __m512d succ_index(const scan *s, __m512d t, int nearest, __m256i *i,
                           __m256i *j)
{
    const bcast *c = &s->c;
    __m512d x, y, pos;
    const __m512d alpha = step(t, c, &x, &y);
    x = _mm512_max_pd(_mm512_min_pd(x, c->thmax), c->thmin);
    y = _mm512_max_pd(_mm512_min_pd(y, c->wmax), c->wmin);
    *i = axis_index(x, c->thmin, s->ihth, s->ilim, nearest, s, &pos);
    *j = axis_index(y, c->wmin, s->ihw, s->jlim, nearest, s, &pos);
    return alpha;
}

/* A lower bound of V_{k+1} over every node read by the successors of the
 * controls between two controls whose successors index (ia, ja) and
 * (ib, jb) (every step is monotone in the control): one or two windows
 * of the band tables, or the stage minimum when the reads span more rows
 * than a band or more than 2 KERN_BAND_COLS columns. */
TGT INL __m512d band_low(const kern_grid *K, const scan *s, __mmask8 valid,
                         int nearest, __m256i ia, __m256i ja, __m256i ib,
                         __m256i jb)
{
    const __m256i top = _mm256_set1_epi32(nearest ? 0 : 1);
    const __m256i i0 = _mm256_min_epi32(ia, ib), j0 = _mm256_min_epi32(ja, jb);
    /* the last row and column read: the node, or the cell's far side */
    const __m256i i1 = _mm256_add_epi32(_mm256_max_epi32(ia, ib), top);
    const __m256i j1 = _mm256_add_epi32(_mm256_max_epi32(ja, jb), top);
    const __m256i dj = _mm256_sub_epi32(j1, j0);
    const __m256i row = _mm256_mullo_epi32(i0, s->nw);
    const __m256i zero = _mm256_setzero_si256();
    const __m256i rbad = _mm256_cmpgt_epi32(_mm256_sub_epi32(i1, i0),
                                            _mm256_set1_epi32(K->brows - 1));
    const __m256i wide = _mm256_cmpgt_epi32(dj, _mm256_set1_epi32(2 * KERN_BAND_COLS - 1));
    const __m256i narrow = _mm256_cmpgt_epi32(_mm256_set1_epi32(2 * KERN_BAND_NARROW), dj);
    const __mmask8 ok = (__mmask8)(valid & ~_mm256_movemask_ps(_mm256_castsi256_ps(
                                                _mm256_or_si256(rbad, wide))));
    const __mmask8 nar = (__mmask8)(ok & _mm256_movemask_ps(_mm256_castsi256_ps(narrow)));
    const __m512d vmin = _mm512_set1_pd(K->Vmin);
    /* Bn follows B in one table (kern_grid.Bn = B + nodes): the narrow
     * lanes read it with their index offset by Bn - B */
    const __m256i w = _mm256_blendv_epi8(_mm256_set1_epi32(KERN_BAND_COLS - 1),
                                         _mm256_set1_epi32(KERN_BAND_NARROW - 1), narrow);
    const __m512i off = _mm512_maskz_mov_epi64(nar, _mm512_set1_epi64((long long)(K->Bn - K->B)));
    const __m512i o1 = _mm512_add_epi64(_mm512_cvtepi32_epi64(_mm256_add_epi32(row, j0)), off);
    const __m512i o2 = _mm512_add_epi64(
        _mm512_cvtepi32_epi64(_mm256_add_epi32(row, _mm256_max_epi32(_mm256_sub_epi32(j1, w), zero))), off);
    const __m512d b1 = _mm512_mask_i64gather_pd(vmin, ok, o1, K->B, 8);
    const __m512d b2 = _mm512_mask_i64gather_pd(vmin, ok, o2, K->B, 8);
    return _mm512_min_pd(b1, b2);
}

/* tau3's magnitude over the controls, which alpha's rounding scales with
 * (with a0's) */
static inline double tau_mag(const kern_grid *K)
{
    return fabs(K->tau[0]) + fabs(K->tau[K->nu - 1]);
}

/* What P's rounding scales with: |alpha| over the controls (at both ends
 * af, al and at P's vertex av), plus alpha's operands (tau3 - a0 may
 * cancel), tmag = tau_mag + |a0|, times |1/a1|. */
TGT INL __m512d alpha_mag(const scan *s, __m512d af, __m512d al, __m512d av, __m512d tmag)
{
    return _mm512_add_pd(
        _mm512_max_pd(_mm512_max_pd(_mm512_abs_pd(af), _mm512_abs_pd(al)), _mm512_abs_pd(av)),
        _mm512_mul_pd(tmag, _mm512_abs_pd(s->c.ia1)));
}

/* The lower end (side < 0) or upper end (side > 0) of the controls whose
 * alpha lies within half of av: u = (alpha - A0) inv_A1, floor / ceil and
 * a control of pad for the rounding of this and of the reciprocals. */
TGT INL __m512d alpha_end(const scan *s, const kern_rows *R, __m512d av,
                          __m512d half, int side)
{
    const __m512d A0 = _mm512_mul_pd(_mm512_sub_pd(_mm512_set1_pd(s->tau[0]), s->c.a0), s->c.ia1);
    const __m512d iA1 = _mm512_set1_pd(R->inv_A1);
    const __m512d x0 = _mm512_mul_pd(_mm512_sub_pd(_mm512_sub_pd(av, half), A0), iA1);
    const __m512d x1 = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(av, half), A0), iA1);
    if (side < 0)
        return _mm512_sub_pd(_mm512_roundscale_pd(_mm512_min_pd(x0, x1),
                                                  _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC),
                             s->one);
    return _mm512_add_pd(_mm512_roundscale_pd(_mm512_max_pd(x0, x1),
                                              _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC),
                         s->one);
}

/* The half-width in alpha around P's vertex av of the controls that can
 * still beat b0 when V >= Vlow on their successors: dt P + Vlow <= b0,
 * with node_fast's margins; 0 where Vlow is +inf. */
TGT INL __m512d half_width(const scan *s, __m512d Pv, __m512d A, __m512d b0,
                           __m512d Vlow)
{
    const bcast *c = &s->c;
    const __m512d eps = _mm512_set1_pd(1e-12);
    const __m512d Vsafe = _mm512_sub_pd(Vlow, _mm512_mul_pd(eps, _mm512_abs_pd(Vlow)));
    /* the reciprocals' rounding (an ulp) is far inside the margins */
    const __m512d Pmax = _mm512_add_pd(
        _mm512_mul_pd(_mm512_sub_pd(b0, Vsafe), s->idt),
        _mm512_mul_pd(eps, _mm512_add_pd(
                               _mm512_mul_pd(_mm512_add_pd(_mm512_abs_pd(b0), _mm512_abs_pd(Vsafe)), s->idt),
                               _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(c->q0),
                                                           _mm512_mul_pd(_mm512_abs_pd(c->q1), A)),
                                             _mm512_mul_pd(c->q2, _mm512_mul_pd(A, A))))));
    const __m512d d = _mm512_mul_pd(_mm512_sub_pd(Pmax, Pv), s->iq2);
    /* max(0, NaN) is NaN, which keeps that side's end at lo or hi */
    const __m512d half = _mm512_sqrt_pd(_mm512_max_pd(s->zero, d));
    /* every successor on that side reads +inf: none of its costs is finite */
    return _mm512_mask_mov_pd(half, _mm512_cmp_pd_mask(Vlow, s->inf, _CMP_EQ_OQ), s->zero);
}

/* Per lane, the controls [l2, h2] (as doubles) of [lo, hi] that can still
 * beat b0, the cost at control u0.  P is convex with its vertex at av, so
 * below u0 a control's P is at least P at its own alpha, and so on: on
 * each side of u0, V_{k+1} over the successors of that side's controls
 * is >= a band minimum (band_low), and dt P(u) + Vlow <= b0 holds only
 * within an alpha interval around av (the quadratic formula).  Lanes
 * whose every successor reads +inf come back empty (l2 > h2); lanes
 * without a finite b0 keep [lo, hi]. */
TGT INL void rows_bound(const kern_grid *K, const scan *s, const kern_rows *R,
                        __mmask8 valid, __m512d lod, __m512d hid, __m512d av,
                        __m512d u0, __m512d b0, __m512d *l2, __m512d *h2)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    __m512d af, al, A, Pv, VL, VR, lo2, hi2;
    __m256i i_f, j_f, i_m, j_m, i_l, j_l;
    af = succ_index(s, tau_of(s, lod), nearest, &i_f, &j_f);
    (void)succ_index(s, tau_of(s, u0), nearest, &i_m, &j_m);
    al = succ_index(s, tau_of(s, hid), nearest, &i_l, &j_l);
    if (K->B) {
        VL = band_low(K, s, valid, nearest, i_f, j_f, i_m, j_m);
        VR = band_low(K, s, valid, nearest, i_m, j_m, i_l, j_l);
    } else {
        /* K->vlow: the stage's minimum on both sides */
        VL = VR = _mm512_set1_pd(K->Vmin);
    }
    A = alpha_mag(s, af, al, av, _mm512_add_pd(_mm512_set1_pd(tau_mag(K)), _mm512_abs_pd(s->c.a0)));
    Pv = crit(av, &s->c);
    /* NaN (an operand of min/max's first place) gives the second */
    lo2 = _mm512_max_pd(alpha_end(s, R, av, half_width(s, Pv, A, b0, VL), -1), lod);
    hi2 = _mm512_min_pd(alpha_end(s, R, av, half_width(s, Pv, A, b0, VR), 1), hid);
    lo2 = _mm512_min_pd(lo2, u0);
    hi2 = _mm512_max_pd(hi2, u0);
    {
        /* no finite cost found: no bound */
        const __mmask8 nob = _mm512_cmp_pd_mask(b0, s->inf, _CMP_EQ_OQ);
        /* every successor reads +inf: so is every cost */
        const __mmask8 dead = _mm512_cmp_pd_mask(VL, s->inf, _CMP_EQ_OQ) &
                              _mm512_cmp_pd_mask(VR, s->inf, _CMP_EQ_OQ);
        lo2 = _mm512_mask_mov_pd(lo2, nob, lod);
        hi2 = _mm512_mask_mov_pd(hi2, nob, hid);
        lo2 = _mm512_mask_mov_pd(lo2, dead, s->one);
        hi2 = _mm512_mask_mov_pd(hi2, dead, s->zero);
    }
    *l2 = lo2;
    *h2 = hi2;
}

/* ---- kern_rows with K->runs: the run search ----
 *
 * Along a node's controls x the successor's positions (in nodes) are
 * affine, pos_w(x) = Aw + Bw x and pos_t(x) = At + Bt x (real arithmetic
 * on the lanes' inputs), so its nearest node changes only where a
 * position crosses a half-integer, and its bilinear cell where one
 * crosses an integer: the controls split into runs that each read one
 * node of V_{k+1} (nearest), or blend the four of one cell, which are at
 * least the cell's minimum in K->C (bilinear).  The lanes' own positions
 * differ from the real ones by far less than eps (a control's 1e-9 or
 * more), so a run's controls are those within eps of its real interval:
 * every control is one of the run its lookup reads (where two crossings
 * fall within 2 eps, the short run between them may read either corner
 * node or cell: it takes the lesser).
 *  1. The runs, in increasing x (both axes' crossings merged), each with
 *     the bound LB = dt P at the control of its range nearest P's vertex
 *     + its node's V or cell's minimum (P is convex: no control of the
 *     range costs less).
 *  2. The exact cost `best` at a control of the box at the run of the
 *     least bound (P's vertex clamped into the run, then into the box):
 *     an upper bound of the node's minimum.
 *  3. Every control that can reach or tie the minimum lies in a run whose
 *     LB is <= best (with margins far above the rounding of LB and of the
 *     lanes' costs): the hull of those runs, narrowed to the controls where
 *     dt P + (the least V of those runs) <= best, is what the scan takes. */

/* The runs a lane group keeps for the second pass (at most
 * KERN_RUNS_MAX: runs_setup takes only rows that kern_runs_take). */
typedef struct runs_run {
    __m512d lb, fs, cb, v;
} runs_run;

/* Bilinear: a run's cell (node indices before the clamp to n - 2) and
 * the lanes where it is tiny (it may read the corner cell instead). */
typedef struct runs_cell {
    __m512i i, j;
    __m512d e; /* the run's end (its last crossing), in controls */
    __mmask8 tiny;
} runs_cell;

/* A row's constants for the run search: the positions' slopes per
 * control (the sign of 1/a1, sg) and their reciprocals; ok = 0 where it
 * does not apply (kern_runs_take). */
typedef struct runs_row {
    double bw, bt, ibw, ibt, mw, mt, sg, tmag;
    double dc, idc; /* dt P's curvature over controls, and 1/dc */
    int32_t cap; /* runs a lane can have over [lo - 1, hi + 1] */
    int ok;
    /* runs_row_low: whether K->RM serves the row, the flat index of its
     * level, the level's rows less one, and the margin in rows */
    int rm_base_ok;
    int32_t rm_base, rm_span;
    double rm_dr, rm_da;
} runs_row;

static void runs_setup(const kern_grid *K, const kern_rows *R, runs_row *r)
{
    const double a = K->hu * R->inv_a1;
    const double wabs = fabs(K->wmin) > fabs(K->wmax) ? fabs(K->wmin) : fabs(K->wmax);
    r->bw = K->dt * a * K->ihw;
    r->bt = K->half_dt2 * a * K->ihth;
    r->sg = R->inv_a1 > 0.0 ? 1.0 : -1.0;
    r->ok = r->bw != 0.0 && r->bt != 0.0 && kern_runs_take(fabs(r->bw) + fabs(r->bt), K->nu);
    r->cap = r->ok ? (int32_t)((double)(K->nu + 1) * (fabs(r->bw) + fabs(r->bt))) + 6 : 0;
    r->ibw = 1.0 / r->bw;
    r->ibt = 1.0 / r->bt;
    /* the magnitudes (in nodes) that a position's rounding scales with */
    r->mw = 3.0 * (fabs(K->wmin) + fabs(K->wmax)) * K->ihw + (double)K->nw;
    r->mt = (3.0 * (fabs(K->thmin) + fabs(K->thmax)) + 2.0 * wabs * K->dt) * K->ihth +
            (double)K->nth;
    r->tmag = tau_mag(K);
    {
        /* runs_bound's dc, the same operations in scalar */
        const double a1c = K->hu * R->inv_a1;
        r->dc = (K->dt * R->q2) * (a1c * a1c);
        r->idc = 1.0 / r->dc;
    }
    r->rm_base_ok = 0;
    if (r->ok && K->RM) {
        /* the most rows a lane's controls can cross (runs_row_low): its
         * span over nu - 1 controls, the margins and the rounding down
         * of both ends; the level of RM whose two windows cover them */
        const int nearest = K->interp == JDT_INTERP_NEAREST;
        double span;
        int l = 0;
        /* the margin: 1e-10 of the magnitudes the positions round with
         * (as eps, in rows): theta's, the step's over the controls, and
         * alpha's operands tau3 and a0 (tau3's rounding of min + u hu
         * included: rm_da |a0| comes per lane); a lane whose margin
         * reaches 1/4 row keeps V_{k+1}'s minimum */
        r->rm_dr = 1e-10 * (r->mt + (double)K->nth +
                            fabs(r->bt) * ((double)(2 * K->nu + 1) + r->tmag * K->ihu)) +
                   1e-9;
        r->rm_da = 1e-10 * fabs(r->bt) * K->ihu;
        span = fabs(r->bt) * (double)(K->nu - 1) + 0.5 + (nearest ? 2.0 : 5.0);
        while (l < KERN_RM_TOP && (double)(2 << l) <= span)
            l++;
        if ((double)(2 << l) > span && (1 << l) <= K->nth) {
            r->rm_base_ok = 1;
            r->rm_base = l * K->nth;
            r->rm_span = (1 << l) - 1;
        }
    }
}

TGT INL __m512d rfloor(__m512d x)
{
    return _mm512_roundscale_pd(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}

TGT INL __m512d rceil(__m512d x)
{
    return _mm512_roundscale_pd(x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
}

/* Nearest: V_{k+1} at nodes (i, j); bilinear: the least V of cells
 * (i, j) (K->C; clamped above to n - 2 as axis_cell does, since a
 * position at n - 1 reads cell n - 2); +inf off the grid.  The indices
 * are int64 lanes with the flat index k = i nw + j: the unsigned compares
 * take negative indices (positions outside the box) as off the grid too. */
TGT INL __m512d runs_node_q(const kern_grid *K, const scan *s, __mmask8 m,
                            __m512i i, __m512i j, __m512i k, __m512i top_i,
                            __m512i top_j, int nearest)
{
    m = _mm512_mask_cmp_epu64_mask(m, i, top_i, _MM_CMPINT_LE);
    m = _mm512_mask_cmp_epu64_mask(m, j, top_j, _MM_CMPINT_LE);
    if (nearest)
        return _mm512_mask_i64gather_pd(s->inf, m, k, s->V, 8);
    /* bilinear: a position at n - 1 reads cell n - 2 */
    k = _mm512_mask_sub_epi64(k, _mm512_cmp_epi64_mask(i, top_i, _MM_CMPINT_EQ), k, s->nwq);
    k = _mm512_mask_sub_epi64(k, _mm512_cmp_epi64_mask(j, top_j, _MM_CMPINT_EQ), k,
                              _mm512_set1_epi64(1));
    return _mm512_mask_i64gather_pd(s->inf, m, k, K->C, 8);
}

/* A cost b widened by the margins of the run search's tests: rel |b| and
 * tM (the rounding of P's terms); every cost that rounds to within them
 * of b is at most this */
TGT INL __m512d cost_thr(__m512d b, __m512d rel, __m512d tM)
{
    return _mm512_add_pd(_mm512_add_pd(b, _mm512_mul_pd(rel, _mm512_abs_pd(b))), tM);
}

/* x (2 - a x): a Newton step towards 1/a from x */
TGT INL __m512d rnewton(__m512d a, __m512d x)
{
    return _mm512_mul_pd(x, _mm512_fnmadd_pd(a, x, _mm512_set1_pd(2.0)));
}

/* A run's tight bound, kept from runs_tight's first pass to its last:
 * the lanes that test it (inc), its lower bound ql, and for the lanes
 * convex enough (cv) its quadratic's margin, vertex, value there and
 * curvature's reciprocal, the reach's margin less its rho term, its
 * controls and V. */
typedef struct tight_run {
    __m512d ql, M, zv, Qv, ia2, dl, fs, cb, v;
    __mmask8 inc, cv;
} tight_run;

/* the AVX2 build's run-search loops on 256-bit halves */
#ifdef JDT_KERNEL_ON_AVX2
#include "runs_avx2.h"
#endif

/* Bilinear pass 2 with a tight bound for each run whose bound is <= thr:
 * along a run the successor stays in one cell and its real positions are
 * affine in the control, so the blend of the cell's four V is a bilinear
 * polynomial of them, and the cost dv + dc (x - uv)^2 + blend a quadratic
 * a2 z^2 + a1 z + a0 in z = x - fs.  Its least value over the run's
 * controls (the integers of [0, cb - fs]), less a margin M for the lanes'
 * rounding of the positions (eps in controls, as the runs' ends, where a
 * control lies within eps of a crossing; else their rounding) and of
 * these sums, is a lower bound of every cost of a control that reads the
 * cell.  A control reading another cell is in that cell's run; tiny runs
 * (which may read the corner cell) and cells with a corner not finite
 * keep the cell-minimum bound, the whole run.
 *  1. Every run of bound <= thr gets its quadratic, and the lanes their
 *     least one's control nearest its vertex (the pick).
 *  2. The exact cost at the pick (the lanes' own operations), where it
 *     is less than *best, takes its place (*best, *cst, and *thr from it):
 *     the cell-minimum bounds order the runs poorly, the quadratics well.
 *  3. The runs whose bound is <= thr; of each, the controls that can
 *     still reach thr: those within rho of its vertex (P's curvature kept
 *     at least half, else the whole run).
 * Into the hull [hl, hh] and Vh, the least cell minimum of the runs
 * taken. */
TGT INL void runs_tight(const scan *s, const runs_run *run,
                        const runs_cell *cell, int32_t it, __mmask8 good,
                        __m512d *thr, __m512d *best, __m512d *cst, __m512d blo,
                        __m512d bhi, __m512d rel, __m512d tM,
                        __m512d x0, __m512d At, __m512d Bt, __m512d Aw,
                        __m512d Bw, __m512d uv, __m512d dv, __m512d dc,
                        __m512d eps, __m512d aop, const runs_row *rr, __m512d *hl,
                        __m512d *hh, __m512d *Vh)
{
    const __m512d zero = s->zero, one = s->one, two = _mm512_set1_pd(2.0);
    const __m512d tiny_m = _mm512_set1_pd(1e-12), big_m = _mm512_set1_pd(1e-9);
    /* the positions' error (in nodes): their rounding here and in the
     * lanes (dround: 1e-12 of the positions' magnitudes, and of alpha's
     * operands aop, in controls, times the slopes), plus the runs' eps, in
     * nodes, for the controls within eps of a crossing */
    const __m512d BtBwa = _mm512_add_pd(_mm512_abs_pd(Bt), _mm512_abs_pd(Bw));
    const __m512d dround = _mm512_mul_pd(
        tiny_m, _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(At), _mm512_abs_pd(Aw)),
                                            _mm512_set1_pd(rr->mt + rr->mw)),
                              _mm512_mul_pd(aop, BtBwa)));
    const __m512d dpos = _mm512_add_pd(_mm512_mul_pd(eps, BtBwa), dround);
    const __m512d BtBw = _mm512_mul_pd(Bt, Bw);
    const __m512d hdc = _mm512_mul_pd(_mm512_set1_pd(0.5), dc);
    const __m512d thr0 = *thr;
    __m512d l = *hl, h = *hh, v = *Vh, qb = s->inf, xb = zero, th;
    tight_run tr[KERN_RUNS_MAX];
    int32_t r, nt = 0, k;
    /* pass 1: the quadratics, and the pick */
#ifdef JDT_KERNEL_ON_AVX2
    nt = runs_tight1_avx2(s, run, cell, it, good, thr0, x0, At, Bt, Aw, Bw, uv, dv, dc, eps,
                          dround, dpos, BtBw, hdc, tr, &qb, &xb);
    (void)r;
    (void)one;
    (void)two;
#else
    for (r = 0; r < it; r++) {
        /* a run of bound +inf (every corner +inf, or off the grid) holds no
         * finite cost: it stays out even where thr0 overflowed to +inf
         * (its cell, maybe off the grid, is never read) */
        const __mmask8 inc = _mm512_mask_cmp_pd_mask(
            _mm512_mask_cmp_pd_mask(good, run[r].lb, thr0, _CMP_LE_OQ), run[r].lb, s->inf,
            _CMP_LT_OQ);
        const __m512d fs = run[r].fs, cb = run[r].cb;
        tight_run *t = &tr[nt];
        __mmask8 tl;
        if (!inc)
            continue;
        nt++;
        KP_N(runs_tested, __builtin_popcount(inc));
        t->inc = inc;
        t->fs = fs;
        t->cb = cb;
        t->v = run[r].v;
        t->ql = run[r].lb;
        t->cv = 0;
        tl = (__mmask8)(inc & ~cell[r].tiny);
        if (tl) {
            const __m512d ci = _mm512_min_pd(_mm512_cvtepi64_pd(cell[r].i), s->ilimd);
            const __m512d cj = _mm512_min_pd(_mm512_cvtepi64_pd(cell[r].j), s->jlimd);
            const __m512i o = _mm512_cvttpd_epi64(_mm512_add_pd(_mm512_mul_pd(ci, s->nwd), cj));
            const __m512i o1 = _mm512_add_epi64(o, s->nwq);
            __m512d r00, r01, r10, r11;
            gather_pair(zero, tl, o, s->V, &r00, &r01);
            gather_pair(zero, tl, o1, s->V, &r10, &r11);
            const __m512d S = _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(r00), _mm512_abs_pd(r01)),
                                            _mm512_add_pd(_mm512_abs_pd(r10), _mm512_abs_pd(r11)));
            /* the four corners finite */
            const __mmask8 tf = _mm512_mask_cmp_pd_mask(tl, S, s->inf, _CMP_LT_OQ);
            /* a run whose first and last controls lie more than eps from
             * its crossings: every control of it reads the cell in the
             * lanes too, at positions that differ from the real ones by
             * their rounding (dround) only; else eps more */
            const __m512d s0r = r ? cell[r - 1].e : x0;
            const __mmask8 edge =
                (__mmask8)(_mm512_cmp_pd_mask(_mm512_sub_pd(fs, s0r), eps, _CMP_LT_OQ) |
                           _mm512_cmp_pd_mask(_mm512_sub_pd(cell[r].e, cb), eps, _CMP_LT_OQ));
            const __m512d dp = _mm512_mask_mov_pd(dround, edge, dpos);
            const __m512d fx0 = _mm512_sub_pd(_mm512_add_pd(At, _mm512_mul_pd(Bt, fs)), ci);
            const __m512d fy0 = _mm512_sub_pd(_mm512_add_pd(Aw, _mm512_mul_pd(Bw, fs)), cj);
            const __m512d d10 = _mm512_sub_pd(r10, r00), d01 = _mm512_sub_pd(r01, r00);
            const __m512d D = _mm512_sub_pd(_mm512_sub_pd(r11, r10), d01);
            const __m512d g = _mm512_sub_pd(fs, uv), Z = _mm512_sub_pd(cb, fs);
            const __m512d a2 = _mm512_add_pd(dc, _mm512_mul_pd(D, BtBw));
            const __m512d t1 = _mm512_mul_pd(_mm512_mul_pd(two, dc), g);
            const __m512d t2 = _mm512_mul_pd(d10, Bt), t3 = _mm512_mul_pd(d01, Bw);
            const __m512d t4 = _mm512_mul_pd(D, _mm512_add_pd(_mm512_mul_pd(fx0, Bw),
                                                              _mm512_mul_pd(fy0, Bt)));
            const __m512d a1 = _mm512_add_pd(_mm512_add_pd(t1, t2), _mm512_add_pd(t3, t4));
            /* the sum of |a1|'s terms: what its rounding scales with */
            const __m512d A1 = _mm512_add_pd(
                _mm512_add_pd(_mm512_abs_pd(t1), _mm512_abs_pd(t2)),
                _mm512_add_pd(_mm512_abs_pd(t3),
                              _mm512_mul_pd(_mm512_abs_pd(D),
                                            _mm512_add_pd(_mm512_abs_pd(_mm512_mul_pd(fx0, Bw)),
                                                          _mm512_abs_pd(_mm512_mul_pd(fy0, Bt))))));
            const __m512d a0 = _mm512_add_pd(
                _mm512_add_pd(dv, _mm512_mul_pd(dc, _mm512_mul_pd(g, g))),
                _mm512_add_pd(_mm512_add_pd(r00, _mm512_mul_pd(d10, fx0)),
                              _mm512_add_pd(_mm512_mul_pd(d01, fy0),
                                            _mm512_mul_pd(D, _mm512_mul_pd(fx0, fy0)))));
            /* convex enough: P's curvature at least half kept */
            const __mmask8 cv = _mm512_mask_cmp_pd_mask(tf, a2, hdc, _CMP_GE_OQ);
            /* 1/a2 to a few ulps (rcp14 and two Newton steps): the vertex,
             * the reach and its margin take its products, whose rounding
             * the margins hold */
            const __m512d ia2 = rnewton(a2, rnewton(a2, _mm512_rcp14_pd(a2)));
            const __m512d zv = _mm512_mul_pd(_mm512_sub_pd(zero, a1), _mm512_mul_pd(_mm512_set1_pd(0.5), ia2));
            /* convex: the least of the run's controls is next to the
             * vertex */
            const __m512d zf = _mm512_min_pd(_mm512_max_pd(rfloor(zv), zero), Z);
            const __m512d zc = _mm512_min_pd(_mm512_max_pd(rceil(zv), zero), Z);
            const __m512d Qf = _mm512_add_pd(a0, _mm512_mul_pd(zf, _mm512_add_pd(a1, _mm512_mul_pd(a2, zf))));
            const __m512d Qc = _mm512_add_pd(a0, _mm512_mul_pd(zc, _mm512_add_pd(a1, _mm512_mul_pd(a2, zc))));
            const __mmask8 fc = _mm512_cmp_pd_mask(Qc, Qf, _CMP_LT_OQ);
            const __m512d Qq = _mm512_min_pd(Qf, Qc);
            const __m512d QZ = _mm512_add_pd(a0, _mm512_mul_pd(Z, _mm512_add_pd(a1, _mm512_mul_pd(a2, Z))));
            /* the least value over [0, Z]: next to the vertex where the
             * curvature is well kept (cv); for a2 >= 0 else, the tangent
             * at 0 below it; concave: at an end */
            const __mmask8 cx = _mm512_mask_cmp_pd_mask(tf, a2, zero, _CMP_GE_OQ);
            const __m512d Qt = _mm512_add_pd(a0, _mm512_min_pd(_mm512_mul_pd(a1, Z), zero));
            const __m512d Qmin = _mm512_mask_mov_pd(
                _mm512_mask_mov_pd(_mm512_min_pd(a0, QZ), cx, Qt), cv, Qq);
            /* z's range: Z, or to zv */
            const __m512d W = _mm512_add_pd(Z, _mm512_mask_mov_pd(zero, cv, _mm512_abs_pd(zv)));
            const __m512d M = _mm512_add_pd(
                _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(4.0), S), dp),
                _mm512_mul_pd(tiny_m,
                              _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(a0), S),
                                            _mm512_mul_pd(W, _mm512_add_pd(
                                                                 _mm512_add_pd(A1, _mm512_abs_pd(a1)),
                                                                 _mm512_mul_pd(_mm512_abs_pd(a2), W))))));
            /* NaN (none expected) in ql keeps the run */
            t->ql = _mm512_mask_mov_pd(t->ql, tf, _mm512_sub_pd(Qmin, M));
            t->M = M;
            t->zv = zv;
            t->ia2 = ia2;
            t->Qv = _mm512_add_pd(a0, _mm512_mul_pd(zv, _mm512_add_pd(a1, _mm512_mul_pd(a2, zv))));
            t->dl = _mm512_add_pd(
                _mm512_mul_pd(big_m, _mm512_add_pd(_mm512_add_pd(one, _mm512_abs_pd(zv)),
                                                   _mm512_mul_pd(A1, ia2))),
                eps);
            t->cv = cv;
            {
                const __mmask8 lt = _mm512_mask_cmp_pd_mask(cv, Qq, qb, _CMP_LT_OQ);
                qb = _mm512_mask_mov_pd(qb, lt, Qq);
                xb = _mm512_mask_mov_pd(xb, lt, _mm512_add_pd(fs, _mm512_mask_mov_pd(zf, fc, zc)));
            }
        }
    }
#endif
    {
        /* pass 2: the exact cost at the pick (a control of the box) */
        const __mmask8 pm = (__mmask8)(_mm512_mask_cmp_pd_mask(good, qb, s->inf, _CMP_LT_OQ) &
                                       _mm512_cmp_pd_mask(xb, blo, _CMP_GE_OQ) &
                                       _mm512_cmp_pd_mask(xb, bhi, _CMP_LE_OQ));
        if (pm) {
            const __m512d c2 = cost_of(s, tau_of(s, xb), pm, 0, 0);
            const __mmask8 lt = _mm512_mask_cmp_pd_mask(pm, c2, *best, _CMP_LT_OQ);
            *best = _mm512_mask_mov_pd(*best, lt, c2);
            *cst = _mm512_mask_mov_pd(*cst, lt, xb);
            *thr = _mm512_mask_mov_pd(*thr, lt, cost_thr(*best, rel, tM));
        }
    }
    th = *thr;
    /* pass 3: the runs that can still reach thr, and their controls */
    for (k = 0; k < nt; k++) {
        const tight_run *t = &tr[k];
        const __mmask8 take = (__mmask8)(t->inc & ~_mm512_cmp_pd_mask(t->ql, th, _CMP_GT_OQ));
        const __mmask8 rc = (__mmask8)(take & t->cv);
        __m512d xlo = t->fs, xhi = t->cb;
        if (!take)
            continue;
        KP_N(runs_kept, __builtin_popcount(take));
        if (rc) {
            /* within rho of the vertex: a2 (z - zv)^2 <= thr + M - Q(zv) */
            const __m512d rho = _mm512_sqrt_pd(_mm512_max_pd(
                _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(th, t->M), t->Qv), t->ia2), zero));
            const __m512d del = _mm512_add_pd(t->dl, _mm512_mul_pd(big_m, rho));
            const __m512d zl = _mm512_sub_pd(_mm512_sub_pd(t->zv, rho), del);
            const __m512d zh = _mm512_add_pd(_mm512_add_pd(t->zv, rho), del);
            /* finite ends only (else the whole run) */
            const __mmask8 fin = _mm512_mask_cmp_pd_mask(
                rc, _mm512_sub_pd(_mm512_sub_pd(zh, zl), _mm512_sub_pd(zh, zl)), zero, _CMP_EQ_OQ);
            xlo = _mm512_mask_max_pd(xlo, fin, xlo, _mm512_add_pd(t->fs, rceil(zl)));
            xhi = _mm512_mask_min_pd(xhi, fin, xhi, _mm512_add_pd(t->fs, rfloor(zh)));
        }
        l = _mm512_mask_min_pd(l, take, l, xlo);
        h = _mm512_mask_max_pd(h, take, h, xhi);
        v = _mm512_mask_min_pd(v, take, v, t->v);
    }
    *hl = l;
    *hh = h;
    *Vh = v;
}

/* Where dt P(x) + v <= t over controls x (dt P = dv + dc (x - uv)^2, dc
 * the row's): |x - uv| <= rho, the returned half-width, widened by *del
 * for the rounding of dv, dc and uv (+inf where t - v is +inf; 0 where
 * it is NaN, v = +inf: every node the lane reads is then +inf, so no
 * cost is finite and the callers, which cut only from a finite cost,
 * take no cut). */
TGT INL __m512d reach(const scan *s, const runs_row *rr, __m512d t, __m512d v, __m512d dv,
                      __m512d uv, __m512d eps, __m512d *del)
{
    const __m512d rhs = _mm512_add_pd(
        _mm512_sub_pd(_mm512_sub_pd(t, v), dv),
        _mm512_mul_pd(_mm512_set1_pd(1e-12), _mm512_add_pd(_mm512_abs_pd(v), _mm512_abs_pd(dv))));
    const __m512d rho = _mm512_sqrt_pd(_mm512_max_pd(_mm512_mul_pd(rhs, _mm512_set1_pd(rr->idc)), s->zero));
    *del = _mm512_add_pd(
        _mm512_mul_pd(_mm512_set1_pd(1e-9),
                      _mm512_add_pd(_mm512_add_pd(s->one, _mm512_abs_pd(uv)), rho)), eps);
    return rho;
}

/* A lower bound of V_{k+1} over every node that the lanes in ok read at
 * controls [lod, hid]: the least V of the theta3 rows their positions
 * At + Bt x cross there, from two reads of K->RM at the row's level
 * (runs_setup); else V_{k+1}'s minimum (K->vlow or the band tables),
 * else -inf.  The rows: those the positions round to (nearest) within dr
 * of a half-integer (dr far above the positions' rounding, as eps:
 * runs_setup), or the cells' two (bilinear; one row of margin each side,
 * for the clamp to n - 2).  Rows off the grid read +inf. */
TGT INL __m512d runs_row_low(const kern_grid *K, const scan *s, const runs_row *rr,
                             __mmask8 ok, __m512d At, __m512d Bt, __m512d lod, __m512d hid,
                             int nearest)
{
    const __m512d vmin = _mm512_set1_pd(K->vlow || K->B ? K->Vmin : -INFINITY);
    const __m512d pa = _mm512_add_pd(At, _mm512_mul_pd(Bt, lod));
    const __m512d pb = _mm512_add_pd(At, _mm512_mul_pd(Bt, hid));
    const __m512d dr = _mm512_add_pd(_mm512_set1_pd(rr->rm_dr),
                                     _mm512_mul_pd(_mm512_set1_pd(rr->rm_da), _mm512_abs_pd(s->c.a0)));
    __m512d lo = rr->sg > 0.0 ? pa : pb, hi = rr->sg > 0.0 ? pb : pa, vr;
    __m256i r0, r1, ia, ib;
    __mmask8 m;
    if (!rr->rm_base_ok)
        return vmin;
    /* the level's windows hold the rows of a margin under 1/4 row */
    ok &= _mm512_cmp_pd_mask(dr, _mm512_set1_pd(0.25), _CMP_LT_OQ);
    if (nearest) {
        lo = _mm512_add_pd(_mm512_sub_pd(lo, dr), s->half);
        hi = _mm512_add_pd(_mm512_add_pd(hi, dr), s->half);
    } else {
        lo = _mm512_sub_pd(_mm512_sub_pd(lo, dr), s->one);
        hi = _mm512_add_pd(_mm512_add_pd(hi, dr), _mm512_set1_pd(2.0));
    }
    /* clamped into [-1, nth], so that the conversion is exact */
    lo = _mm512_min_pd(_mm512_max_pd(rfloor(lo), _mm512_set1_pd(-1.0)), s->ilimd1);
    hi = _mm512_min_pd(_mm512_max_pd(rfloor(hi), _mm512_set1_pd(-1.0)), s->ilimd1);
    r0 = _mm256_max_epi32(_mm512_cvttpd_epi32(lo), _mm256_setzero_si256());
    r1 = _mm256_min_epi32(_mm512_cvttpd_epi32(hi), _mm256_set1_epi32(K->nth - 1));
    /* lanes with a row on the grid (NaN positions fail) */
    m = (__mmask8)(ok & _mm512_cmp_pd_mask(lo, hi, _CMP_LE_OQ));
    m &= (__mmask8)_mm512_mask_cmp_epi32_mask((__mmask16)m, _mm512_castsi256_si512(r0),
                                               _mm512_castsi256_si512(r1), _MM_CMPINT_LE);
    {
        /* windows [r0, r0 + span] and [r1 - span, r1], each moved into
         * the rows (r1 - r0 <= 2 span + 1 by the level's choice) */
        const __m256i last = _mm256_set1_epi32(K->nth - 1 - rr->rm_span),
                      base = _mm256_set1_epi32(rr->rm_base);
        ia = _mm256_add_epi32(_mm256_min_epi32(r0, last), base);
        ib = _mm256_add_epi32(
            _mm256_min_epi32(_mm256_max_epi32(_mm256_sub_epi32(r1, _mm256_set1_epi32(rr->rm_span)), r0),
                             last),
            base);
    }
    vr = _mm512_min_pd(_mm512_mask_i32gather_pd(s->inf, m, ia, K->RM, 8),
                       _mm512_mask_i32gather_pd(s->inf, m, ib, K->RM, 8));
    /* lanes not ok keep vmin; ok lanes with no row on the grid, +inf */
    vr = _mm512_mask_mov_pd(vmin, ok, vr);
    return _mm512_max_pd(vr, vmin);
}

/* A lane group's state from runs_prep to runs_walk: the positions'
 * offsets, eps, the controls surely in the box, P's vertex, the costs'
 * rounding, the lanes the search takes, the first cost b0 and its
 * control, the walk's controls, and its first crossings and node
 * indices.  A row's groups are prepared in one pass before their walks
 * (runs_rows), so that the set-ups' latencies (a cost, a square root)
 * overlap instead of holding back each walk. */
typedef struct runs_vec {
    __m512d Aw, At, eps, blo, bhi, uv, ru, dv, tM, lod, hid, b0, c0, wlo, whi, nbw, nbt;
    __m512i ii, jj, kk;
    __mmask8 ok;
} runs_vec;

/* The run search's set-up for the lanes in valid, over their controls
 * [lod, hid] (s holds their nodes' constants, rows_load), into *v. */
TGT INL void runs_prep(const kern_grid *K, const scan *s, const runs_row *rr,
                       __mmask8 valid, __m512d lod, __m512d hid, runs_vec *v,
                       int nearest, int own)
{
    const bcast *c = &s->c;
    const __m512d one = s->one, inf = s->inf;
    const __m512d Bw = _mm512_set1_pd(rr->bw), Bt = _mm512_set1_pd(rr->bt);
    const __m512d iBw = _mm512_set1_pd(rr->ibw), iBt = _mm512_set1_pd(rr->ibt);
    /* crossings are |1/B| controls apart; the node index moves by sg */
    const __m512d gw = _mm512_set1_pd(fabs(rr->ibw)), gt = _mm512_set1_pd(fabs(rr->ibt));
    /* the node (nearest) or cell (bilinear) changes where the position
     * crosses a half-integer or an integer: the next crossing is at the
     * index + hs */
    const __m512d hs = _mm512_set1_pd(nearest ? 0.5 * rr->sg : rr->sg > 0.0 ? 1.0 : 0.0);
    const __m512d h0 = nearest ? s->half : s->zero;
    const __m512d alpha0 = _mm512_mul_pd(_mm512_sub_pd(s->tau0, c->a0), c->ia1);
    const __m512d Aw = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(c->w, _mm512_mul_pd(c->dt, alpha0)),
                                                   c->wmin), s->ihw);
    const __m512d At = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(c->thw, _mm512_mul_pd(c->h2, alpha0)),
                                                   c->thmin), s->ihth);
    /* eps, in controls: 1e-11 of the magnitudes that the positions round
     * with (some 10^4 times their rounding) */
    const __m512d tmag = _mm512_add_pd(_mm512_set1_pd(rr->tmag), _mm512_abs_pd(c->a0));
    const __m512d eps = _mm512_add_pd(
        _mm512_mul_pd(_mm512_set1_pd(1e-11),
                      _mm512_add_pd(_mm512_add_pd(
                                        _mm512_mul_pd(_mm512_add_pd(_mm512_set1_pd(rr->mw), _mm512_abs_pd(Aw)), gw),
                                        _mm512_mul_pd(_mm512_add_pd(_mm512_set1_pd(rr->mt), _mm512_abs_pd(At)), gt)),
                                    /* alpha's operands, in controls */
                                    _mm512_add_pd(_mm512_set1_pd((double)K->nu),
                                                  _mm512_mul_pd(tmag, _mm512_set1_pd(K->ihu))))),
        _mm512_set1_pd(1e-9));
    /* the controls surely in the box: positions in [0, n - 1] */
    const __m512d xw0 = _mm512_mul_pd(_mm512_sub_pd(s->zero, Aw), iBw);
    const __m512d xw1 = _mm512_mul_pd(_mm512_sub_pd(_mm512_set1_pd((double)(K->nw - 1)), Aw), iBw);
    const __m512d xt0 = _mm512_mul_pd(_mm512_sub_pd(s->zero, At), iBt);
    const __m512d xt1 = _mm512_mul_pd(_mm512_sub_pd(_mm512_set1_pd((double)(K->nth - 1)), At), iBt);
    const __m512d ilo = rceil(_mm512_add_pd(
        _mm512_max_pd(_mm512_min_pd(xw0, xw1), _mm512_min_pd(xt0, xt1)), eps));
    const __m512d ihi = rfloor(_mm512_sub_pd(
        _mm512_min_pd(_mm512_max_pd(xw0, xw1), _mm512_max_pd(xt0, xt1)), eps));
    if (own) {
        /* the node's interval from the positions (R->lo NULL; in place of
         * rows_interval): every in-box control's positions lie in [0, n - 1]
         * up to far less than eps, so its control lies within eps of the
         * controls where the real positions do, and a control more each
         * side; lanes where eps is not under 1/4 control, or a position
         * or q0 + q1 + q2 is not finite (kern_intervals' kind 2), every
         * control, scanned with the box test (the reference's result) */
        const __m512d top = s->top;
        const __m512d olo = _mm512_max_pd(
            _mm512_sub_pd(rfloor(_mm512_sub_pd(
                              _mm512_max_pd(_mm512_min_pd(xw0, xw1), _mm512_min_pd(xt0, xt1)), eps)),
                          one),
            s->zero);
        const __m512d ohi = _mm512_min_pd(
            _mm512_add_pd(rceil(_mm512_add_pd(
                              _mm512_min_pd(_mm512_max_pd(xw0, xw1), _mm512_max_pd(xt0, xt1)), eps)),
                          one),
            top);
        const __m512d qs = _mm512_add_pd(_mm512_add_pd(c->q0, c->q1), c->q2);
        const __mmask8 fine = (__mmask8)(
            _mm512_cmp_pd_mask(eps, _mm512_set1_pd(0.25), _CMP_LT_OQ) &
            _mm512_cmp_pd_mask(_mm512_sub_pd(Aw, Aw), s->zero, _CMP_EQ_OQ) &
            _mm512_cmp_pd_mask(_mm512_sub_pd(At, At), s->zero, _CMP_EQ_OQ) &
            _mm512_cmp_pd_mask(_mm512_sub_pd(qs, qs), s->zero, _CMP_EQ_OQ));
        /* no control in the box: [0, -1] */
        const __mmask8 none = _mm512_mask_cmp_pd_mask(fine, olo, ohi, _CMP_GT_OQ);
        lod = _mm512_mask_mov_pd(s->zero, fine & ~none, olo);
        hid = _mm512_mask_mov_pd(_mm512_mask_mov_pd(top, none, _mm512_set1_pd(-1.0)),
                                 fine & ~none, ohi);
        valid &= fine;
    }
    /* P's vertex: alpha av, control uv (real) and ru (nearest); over
     * controls x, dt P = dv + dc (x - uv)^2 */
    const __m512d av = _mm512_mul_pd(_mm512_sub_pd(s->zero, c->q1),
                                     _mm512_mul_pd(_mm512_set1_pd(0.5), s->iq2));
    const __m512d uv = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(av, s->a1), c->a0),
                                                   s->tau0), _mm512_set1_pd(K->ihu));
    const __m512d ru = _mm512_roundscale_pd(uv, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const __m512d Pv = crit(av, c);
    const __m512d dv = _mm512_mul_pd(c->dt, Pv);
    /* the row's (runs_setup) */
    const __m512d dc = _mm512_set1_pd(rr->dc);
    /* alpha_mag's bound without the ends' alphas: |alpha| at any
     * control is at most tmag |1/a1| (up to rounding), so this is no
     * less than alpha_mag's max(|alpha|) + tmag |1/a1| */
    const __m512d A = _mm512_add_pd(_mm512_abs_pd(av),
                                    _mm512_mul_pd(_mm512_add_pd(tmag, tmag), _mm512_abs_pd(c->ia1)));
    /* rounding of the costs, far inside: 1e-12 of their terms */
    const __m512d tM = _mm512_mul_pd(
        _mm512_set1_pd(1e-12),
        _mm512_mul_pd(c->dt, _mm512_add_pd(_mm512_add_pd(_mm512_abs_pd(c->q0),
                                                         _mm512_mul_pd(_mm512_abs_pd(c->q1), A)),
                                           _mm512_mul_pd(c->q2, _mm512_mul_pd(A, A)))));
    const __m512d rel = _mm512_set1_pd(4e-12);
    /* lanes the search can take: finite constants, eps well under a
     * control, P's curvature over controls normal and its vertex within
     * 2^50 controls (so that no bound is NaN) */
    const __mmask8 ok = (__mmask8)(valid &
        _mm512_cmp_pd_mask(eps, _mm512_set1_pd(0.25), _CMP_LT_OQ) &
        _mm512_cmp_pd_mask(_mm512_abs_pd(uv), _mm512_set1_pd(0x1p50), _CMP_LT_OQ) &
        _mm512_cmp_pd_mask(dc, _mm512_set1_pd(0x1p-1000), _CMP_GT_OQ) &
        _mm512_cmp_pd_mask(dc, inf, _CMP_LT_OQ) &
        _mm512_cmp_pd_mask(_mm512_sub_pd(tM, tM), s->zero, _CMP_EQ_OQ));
    /* A first cost b0, at P's vertex (clamped into the controls surely in
     * the box): no control x with dt P(x) + V_{k+1}'s minimum above it
     * (with the margins of thr below) can reach the minimum, so the walk
     * takes only those around the vertex where dc (x - uv)^2 <= b0 - dv -
     * Vmin (the narrowing's margins).  Vmin is known where K->vlow or the
     * band tables are (else no cut). */
    const __m512d blo = _mm512_max_pd(ilo, lod), bhi = _mm512_min_pd(ihi, hid);
    const __m512d c0 = _mm512_min_pd(_mm512_max_pd(ru, blo), bhi);
    const __mmask8 h0m = (__mmask8)(ok & _mm512_cmp_pd_mask(blo, bhi, _CMP_LE_OQ));
    const __m512d b0 = cost_of(s, tau_of(s, c0), h0m, nearest, 0);
    __m512d wlo = lod, whi = hid;
    {
        const __m512d vmin = runs_row_low(K, s, rr, ok, At, Bt, lod, hid, nearest);
        const __m512d t0 = cost_thr(b0, rel, tM);
        __m512d del;
        const __m512d rho = reach(s, rr, t0, vmin, dv, uv, eps, &del);
        /* a finite cut, from a finite cost */
        const __mmask8 fin = _mm512_mask_cmp_pd_mask(
            _mm512_mask_cmp_pd_mask(h0m, b0, inf, _CMP_LT_OQ), _mm512_sub_pd(rho, rho), s->zero,
            _CMP_EQ_OQ);
        wlo = _mm512_mask_max_pd(wlo, fin, wlo, rceil(_mm512_sub_pd(_mm512_sub_pd(uv, rho), del)));
        whi = _mm512_mask_min_pd(whi, fin, whi, rfloor(_mm512_add_pd(_mm512_add_pd(uv, rho), del)));
        /* the walk keeps c0's run */
        wlo = _mm512_mask_min_pd(wlo, fin, wlo, c0);
        whi = _mm512_mask_max_pd(whi, fin, whi, c0);
    }
    /* from control wlo - 1 to whi + 1, so that the nodes of wlo and whi
     * are among the runs */
    const __m512d x0 = _mm512_sub_pd(wlo, one);
    __m512d jd = rfloor(_mm512_add_pd(_mm512_add_pd(Aw, _mm512_mul_pd(Bw, x0)), h0));
    __m512d id = rfloor(_mm512_add_pd(_mm512_add_pd(At, _mm512_mul_pd(Bt, x0)), h0));
    __m512d nbw = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(jd, hs), Aw), iBw);
    __m512d nbt = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(id, hs), At), iBt);
    /* the node indices as integers too, and the flat index: the loop
     * steps them with integer adds */
    __m512i ii = _mm512_cvttpd_epi64(id), jj = _mm512_cvttpd_epi64(jd);
    __m512i kk = _mm512_cvttpd_epi64(_mm512_add_pd(_mm512_mul_pd(id, s->nwd), jd));
    v->Aw = Aw;
    v->At = At;
    v->eps = eps;
    v->blo = blo;
    v->bhi = bhi;
    v->uv = uv;
    v->ru = ru;
    v->dv = dv;
    v->tM = tM;
    v->lod = lod;
    v->hid = hid;
    v->b0 = b0;
    v->c0 = c0;
    v->wlo = wlo;
    v->whi = whi;
    v->nbw = nbw;
    v->nbt = nbt;
    v->ii = ii;
    v->jj = jj;
    v->kk = kk;
    v->ok = ok;
}

/* rows_bound's [l2, h2] by the run search for the lane group that
 * runs_prep left in *v (s holds its nodes' constants), and the cost *ub
 * that every control outside them exceeds. */
/* What pass 1 leaves for the rest (runs_walk_x with phase 1 and 2). */
typedef struct runs_p1 {
    __m512d Lmin, mfs, mcb;
    __mmask8 act;
    int32_t it;
} runs_p1;

/* runs_walk in phases (nearest): phase 0 both passes; 1 pass 1 alone,
 * into *st and runx; 2 the rest from them (the walks of a few lane groups
 * first, then their rests, which then overlap) */
TGT INL void runs_walk_x(const kern_grid *K, const scan *s, const runs_row *rr,
                         const runs_vec *v, __m512d *l2, __m512d *h2, __m512d *ub,
                         int nearest, int phase, runs_p1 *st, runs_run *runx)
{
    const __m512d one = s->one, inf = s->inf, ninf = _mm512_set1_pd(-INFINITY);
    const __m512d Bw = _mm512_set1_pd(rr->bw), Bt = _mm512_set1_pd(rr->bt);
    const __m512d gw = _mm512_set1_pd(fabs(rr->ibw)), gt = _mm512_set1_pd(fabs(rr->ibt));
    const __m512d Aw = v->Aw, At = v->At, eps = v->eps, eps2 = _mm512_add_pd(eps, eps);
    const __m512d uv = v->uv, ru = v->ru, dv = v->dv, tM = v->tM;
    const __m512d lod = v->lod, hid = v->hid, b0 = v->b0, c0 = v->c0;
    const __m512d blo = v->blo, bhi = v->bhi;
    const __m512d dc = _mm512_set1_pd(rr->dc);
    const __m512d rel = _mm512_set1_pd(4e-12);
    const __mmask8 ok = v->ok;
    const __m512d x0 = _mm512_sub_pd(v->wlo, one), x1 = _mm512_add_pd(v->whi, one);
    __m512d nbw = v->nbw, nbt = v->nbt;
    __m512i ii = v->ii, jj = v->jj, kk = v->kk;
    const __m512i sgq = _mm512_set1_epi64(rr->sg > 0.0 ? 1 : -1);
    const __m512i sgnq = _mm512_set1_epi64(rr->sg > 0.0 ? (long long)K->nw : -(long long)K->nw);
    const __m512i top_i = _mm512_set1_epi64(K->nth - 1), top_j = _mm512_set1_epi64(K->nw - 1);
    __m512d s0 = x0, fs = rceil(_mm512_sub_pd(x0, eps));
    __m512d Lmin = inf, xm, mfs = lod, mcb = hid, hl = inf, hh = ninf, Vh = inf;
    __mmask8 act = ok, lastw = 0;
    int32_t it, r, cap;
    /* the runs' bounds, V and ranges, kept for the second pass */
    runs_run run_own[KERN_RUNS_MAX];
    runs_run *const run = phase ? runx : run_own;
    /* bilinear: each run's cell indices (unclamped) and its tiny lanes */
    runs_cell cell[KERN_RUNS_MAX];
    cap = ok ? rr->cap : 0;
    KP_NOW(kp1);
    if (phase == 2) {
        Lmin = st->Lmin;
        mfs = st->mfs;
        mcb = st->mcb;
        act = st->act;
        cap = 0;
    }
    /* pass 1: the runs in increasing control order, and the least bound */
#ifdef JDT_KERNEL_ON_AVX2
    it = runs_walk1_avx2(K, s, nearest, cap, &act, nbw, nbt, ii, jj, kk, fs, s0, x1, eps, ru,
                         uv, dv, dc, gw, gt, sgq, sgnq, top_i, top_j, &Lmin, &mfs, &mcb, run,
                         cell);
    (void)lastw;
    (void)eps2;
#else
    for (it = 0; act && it < cap; it++) {
        KP_N(lane_steps, __builtin_popcount(act));
        const __m512d e = _mm512_min_pd(_mm512_min_pd(nbw, nbt), x1);
        const __mmask8 mw = _mm512_cmp_pd_mask(nbw, nbt, _CMP_LE_OQ);
        const __m512d fa = rceil(_mm512_sub_pd(e, eps)), cb = rfloor(_mm512_add_pd(e, eps));
        __m512d Vr = runs_node_q(K, s, act, ii, jj, kk, top_i, top_j, nearest);
        __m512d xl, d, LB;
        {
            /* a run shorter than 2 eps after a crossing: the corner node
             * of the other order too */
            const __mmask8 tiny = (__mmask8)(act & (it ? 0xff : 0) &
                                             _mm512_cmp_pd_mask(_mm512_sub_pd(e, s0), eps2, _CMP_LT_OQ));
            if (!nearest) {
                cell[it].i = ii;
                cell[it].j = jj;
                cell[it].e = e;
                cell[it].tiny = tiny;
            }
            if (tiny) {
                /* (i + di, j - di): di = sg after a dtheta3 crossing (j
                 * not yet moved, i moved), -sg after a theta3 one */
                const __m512i di = _mm512_mask_blend_epi64(
                    lastw, _mm512_sub_epi64(_mm512_setzero_si512(), sgq), sgq);
                const __m512i dk = _mm512_mask_blend_epi64(lastw, _mm512_sub_epi64(sgq, sgnq),
                                                           _mm512_sub_epi64(sgnq, sgq));
                Vr = _mm512_mask_min_pd(Vr, tiny, Vr,
                                        runs_node_q(K, s, tiny, _mm512_add_epi64(ii, di),
                                                    _mm512_sub_epi64(jj, di), _mm512_add_epi64(kk, dk),
                                                    top_i, top_j, nearest));
            }
        }
        /* the bound over the run's controls [fs, cb] (+inf if none) */
        xl = _mm512_min_pd(_mm512_max_pd(ru, fs), cb);
        d = _mm512_sub_pd(xl, uv);
        LB = _mm512_add_pd(_mm512_add_pd(dv, _mm512_mul_pd(dc, _mm512_mul_pd(d, d))), Vr);
        LB = _mm512_mask_mov_pd(inf, _mm512_mask_cmp_pd_mask(act, fs, cb, _CMP_LE_OQ), LB);
        {
            /* the first run of the least bound (strict <; a NaN bound,
             * none expected, leaves it as it is) */
            const __mmask8 lt = _mm512_cmp_pd_mask(LB, Lmin, _CMP_LT_OQ);
            Lmin = _mm512_mask_mov_pd(Lmin, lt, LB);
            mfs = _mm512_mask_mov_pd(mfs, lt, fs);
            mcb = _mm512_mask_mov_pd(mcb, lt, cb);
        }
        run[it].lb = LB;
        run[it].fs = fs;
        run[it].cb = cb;
        run[it].v = Vr;
        /* the next run: the sums off the loop's chain, then selects */
        nbw = _mm512_mask_mov_pd(nbw, mw, _mm512_add_pd(nbw, gw));
        nbt = _mm512_mask_mov_pd(_mm512_add_pd(nbt, gt), mw, nbt);
        jj = _mm512_mask_add_epi64(jj, mw, jj, sgq);
        ii = _mm512_mask_add_epi64(ii, (__mmask8)~mw, ii, sgq);
        kk = _mm512_add_epi64(kk, _mm512_mask_blend_epi64(mw, sgnq, sgq));
        lastw = mw;
        s0 = e;
        fs = fa;
        act = _mm512_mask_cmp_pd_mask(act, e, x1, _CMP_LT_OQ);
    }
#endif
    if (phase == 1) {
        st->Lmin = Lmin;
        st->mfs = mfs;
        st->mcb = mcb;
        st->act = act;
        st->it = it;
        {
            KP_NOW(kpw);
            KP_T(walk, kp1, kpw);
        }
        return;
    }
    if (phase == 2)
        it = st->it;
    KP_NOW(kp2);
    if (phase == 0) {
        KP_T(walk, kp1, kp2);
    }
    KP_N(steps, it);
    /* P's vertex clamped into the controls of the run of the least bound */
    xm = _mm512_min_pd(_mm512_max_pd(ru, mfs), mcb);
    {
        /* lanes the search finished */
        const __mmask8 done = (__mmask8)(ok & ~act);
        /* the exact cost at a control in the box, near the least bound,
         * or b0 where that is less: every control that can reach or tie
         * the minimum lies in a run whose bound is at most that cost (with
         * margins) */
        const __m512d cx = _mm512_min_pd(_mm512_max_pd(xm, blo), bhi);
        const __mmask8 have = (__mmask8)(done & _mm512_cmp_pd_mask(Lmin, inf, _CMP_LT_OQ) &
                                         _mm512_cmp_pd_mask(blo, bhi, _CMP_LE_OQ));
        const __mmask8 need = _mm512_mask_cmp_pd_mask(have, cx, c0, _CMP_NEQ_OQ);
        __m512d best = _mm512_mask_mov_pd(inf, have, b0), cst = c0;
        if (need) {
            const __m512d b1 = cost_of(s, tau_of(s, cx), need, nearest, 0);
            const __mmask8 lt = _mm512_mask_cmp_pd_mask(need, b1, best, _CMP_LT_OQ);
            best = _mm512_mask_mov_pd(best, lt, b1);
            cst = _mm512_mask_mov_pd(cst, lt, cx);
        }
        const __mmask8 good = _mm512_mask_cmp_pd_mask(have, best, inf, _CMP_LT_OQ);
        __m512d thr = cost_thr(best, rel, tM);
        /* no bound is finite: every control reads +inf */
        const __mmask8 dead = (__mmask8)(done & _mm512_cmp_pd_mask(Lmin, inf, _CMP_EQ_OQ));
        __m512d lo2, hi2;
        /* pass 2: the hull of the runs whose bound is <= thr, and the least
         * V they read */
        if (!nearest) {
            /* alpha's operands in controls (as in eps) */
            const __m512d aop = _mm512_add_pd(
                _mm512_set1_pd((double)K->nu),
                _mm512_mul_pd(_mm512_add_pd(_mm512_set1_pd(rr->tmag), _mm512_abs_pd(s->c.a0)),
                              _mm512_set1_pd(K->ihu)));
            runs_tight(s, run, cell, it, good, &thr, &best, &cst, blo, bhi, rel, tM, x0, At, Bt,
                       Aw, Bw, uv, dv, dc, eps, aop,
                       rr, &hl, &hh, &Vh);
        } else {
            /* two sets of accumulators (even and odd runs), so that the
             * masked min and max chains overlap */
            __m512d hl1 = inf, hh1 = ninf, Vh1 = inf;
            for (r = 0; r + 1 < it; r += 2) {
                const __mmask8 inc = _mm512_mask_cmp_pd_mask(good, run[r].lb, thr, _CMP_LE_OQ);
                const __mmask8 inc1 = _mm512_mask_cmp_pd_mask(good, run[r + 1].lb, thr, _CMP_LE_OQ);
                hl = _mm512_mask_min_pd(hl, inc, hl, run[r].fs);
                hh = _mm512_mask_max_pd(hh, inc, hh, run[r].cb);
                Vh = _mm512_mask_min_pd(Vh, inc, Vh, run[r].v);
                hl1 = _mm512_mask_min_pd(hl1, inc1, hl1, run[r + 1].fs);
                hh1 = _mm512_mask_max_pd(hh1, inc1, hh1, run[r + 1].cb);
                Vh1 = _mm512_mask_min_pd(Vh1, inc1, Vh1, run[r + 1].v);
            }
            if (r < it) {
                const __mmask8 inc = _mm512_mask_cmp_pd_mask(good, run[r].lb, thr, _CMP_LE_OQ);
                hl = _mm512_mask_min_pd(hl, inc, hl, run[r].fs);
                hh = _mm512_mask_max_pd(hh, inc, hh, run[r].cb);
                Vh = _mm512_mask_min_pd(Vh, inc, Vh, run[r].v);
            }
            hl = _mm512_min_pd(hl, hl1);
            hh = _mm512_max_pd(hh, hh1);
            Vh = _mm512_min_pd(Vh, Vh1);
        }
        {
            /* dt P + Vh <= thr within the hull: dc (x - uv)^2 <= rhs, with
             * margins for the rounding of dv, dc and uv (where dc is 0,
             * or rhs not finite, the hull alone) */
            __m512d del;
            const __m512d rho = reach(s, rr, thr, Vh, dv, uv, eps, &del);
            const __mmask8 fin = _mm512_cmp_pd_mask(_mm512_sub_pd(rho, rho), s->zero, _CMP_EQ_OQ);
            lo2 = _mm512_mask_mov_pd(lod, fin, rceil(_mm512_sub_pd(_mm512_sub_pd(uv, rho), del)));
            hi2 = _mm512_mask_mov_pd(hid, fin, rfloor(_mm512_add_pd(_mm512_add_pd(uv, rho), del)));
        }
        lo2 = _mm512_max_pd(_mm512_max_pd(lo2, hl), lod);
        hi2 = _mm512_min_pd(_mm512_min_pd(hi2, hh), hid);
        lo2 = _mm512_min_pd(lo2, cst);
        hi2 = _mm512_max_pd(hi2, cst);
        lo2 = _mm512_mask_mov_pd(lod, good, lo2);
        hi2 = _mm512_mask_mov_pd(hid, good, hi2);
        lo2 = _mm512_mask_mov_pd(lo2, dead, one);
        hi2 = _mm512_mask_mov_pd(hi2, dead, s->zero);
        *l2 = lo2;
        *h2 = hi2;
        *ub = _mm512_mask_mov_pd(inf, good, best);
    }
    {
        KP_NOW(kp3);
        KP_T(post, kp2, kp3);
    }
#ifdef JDT_KERN_PROFILE
    if (kp_reach) {
        /* (JDT_PROFILE_REACH=1) the first cut's half-width, capped at
         * the controls, from b0 and from the better cost *ub, in 1/1000
         * controls, over the lanes with both finite; V bounded as the
         * first cut bounds it (runs_prep) */
        const __m512d vmin = runs_row_low(K, s, rr, ok, At, _mm512_set1_pd(rr->bt), lod, hid,
                                          nearest);
        const __m512d cap = _mm512_set1_pd((double)K->nu), best = *ub;
        const __m512d ta = cost_thr(b0, rel, tM);
        const __m512d tb = cost_thr(best, rel, tM);
        __m512d da, db;
        const __m512d ra = _mm512_min_pd(reach(s, rr, ta, vmin, dv, uv, eps, &da), cap);
        const __m512d rb = _mm512_min_pd(reach(s, rr, tb, vmin, dv, uv, eps, &db), cap);
        const __mmask8 g2 = (__mmask8)(ok & _mm512_cmp_pd_mask(best, inf, _CMP_LT_OQ) &
                                       _mm512_cmp_pd_mask(b0, inf, _CMP_LT_OQ) &
                                       _mm512_cmp_pd_mask(_mm512_sub_pd(ra, ra), s->zero, _CMP_EQ_OQ) &
                                       _mm512_cmp_pd_mask(_mm512_sub_pd(rb, rb), s->zero, _CMP_EQ_OQ));
        KP_N(reach_b0, 1000.0 * _mm512_mask_reduce_add_pd(g2, ra));
        KP_N(reach_best, 1000.0 * _mm512_mask_reduce_add_pd(g2, rb));
        KP_N(reach_lanes, __builtin_popcount(g2));
    }
#endif
}

TGT INL void runs_walk(const kern_grid *K, const scan *s, const runs_row *rr,
                       const runs_vec *v, __m512d *l2, __m512d *h2, __m512d *ub,
                       int nearest)
{
    runs_walk_x(K, s, rr, v, l2, h2, ub, nearest, 0, NULL, NULL);
}

/* The run search for one lane group: runs_prep, then runs_walk. */
TGT INL void runs_bound(const kern_grid *K, const scan *s, const runs_row *rr,
                        __mmask8 valid, __m512d lod, __m512d hid, __m512d *l2,
                        __m512d *h2, __m512d *ub, int nearest)
{
    runs_vec v;
    runs_prep(K, s, rr, valid, lod, hid, &v, nearest, 0);
    runs_walk(K, s, rr, &v, l2, h2, ub, nearest);
}

/* The minimum of two running minima a and b (each of controls in
 * increasing order) into *vmin, *vidx: b wins where lower, or equal with a
 * lower index (an index of -1: none). */
TGT INL void merge2(const scan *s, __m512d amin, __m512d aidx, __m512d bmin,
                    __m512d bidx, __m512d *vmin, __m512d *vidx)
{
    const __mmask8 lt = _mm512_cmp_pd_mask(bmin, amin, _CMP_LT_OQ) |
                        (_mm512_cmp_pd_mask(bmin, amin, _CMP_EQ_OQ) &
                         _mm512_cmp_pd_mask(bidx, aidx, _CMP_LT_OQ) &
                         _mm512_cmp_pd_mask(bidx, s->zero, _CMP_GE_OQ));
    *vmin = _mm512_mask_mov_pd(amin, lt, bmin);
    *vidx = _mm512_mask_mov_pd(aidx, lt, bidx);
}

/* Controls klo..khi in increasing order for the lanes in live: the strict
 * < keeps the first of equal costs. */
TGT INL void rows_loop(const scan *s, __mmask8 live, int32_t klo, int32_t khi,
                       int nearest, int boxed, __m512d *vmin, __m512d *vidx)
{
    /* two running minima, of the even and the odd steps from klo, each
     * in increasing order; merged with equal costs to the lower index */
    __m512d amin = *vmin, aidx = *vidx, bmin = s->inf, bidx = _mm512_set1_pd(-1.0);
    __m512d kd = _mm512_set1_pd((double)klo);
    const __m512d two = _mm512_set1_pd(2.0), one = s->one;
    int32_t k;
    for (k = klo; k + 1 <= khi; k += 2) {
        const __m512d ca = cost_of(s, _mm512_set1_pd(s->tau[k]), live, nearest, boxed);
        const __m512d cb = cost_of(s, _mm512_set1_pd(s->tau[k + 1]), live, nearest, boxed);
        const __mmask8 la = _mm512_cmp_pd_mask(ca, amin, _CMP_LT_OQ);
        const __mmask8 lb = _mm512_cmp_pd_mask(cb, bmin, _CMP_LT_OQ);
        amin = _mm512_mask_mov_pd(amin, la, ca);
        aidx = _mm512_mask_mov_pd(aidx, la, kd);
        bmin = _mm512_mask_mov_pd(bmin, lb, cb);
        bidx = _mm512_mask_mov_pd(bidx, lb, _mm512_add_pd(kd, one));
        kd = _mm512_add_pd(kd, two);
    }
    if (k <= khi) {
        const __m512d ca = cost_of(s, _mm512_set1_pd(s->tau[k]), live, nearest, boxed);
        const __mmask8 la = _mm512_cmp_pd_mask(ca, amin, _CMP_LT_OQ);
        amin = _mm512_mask_mov_pd(amin, la, ca);
        aidx = _mm512_mask_mov_pd(aidx, la, kd);
    }
    merge2(s, amin, aidx, bmin, bidx, vmin, vidx);
}

/* Each lane in live its own controls l2..h2 (integral doubles), in
 * increasing order: the strict < keeps the first of equal costs.  Two
 * running minima (even and odd steps), merged as in rows_loop. */
TGT INL void lanes_loop(const scan *s, __mmask8 live, __m512d l2, __m512d h2,
                        int32_t steps, int nearest, int boxed, __m512d *vmin,
                        __m512d *vidx)
{
    __m512d amin = *vmin, aidx = *vidx, bmin = s->inf, bidx = _mm512_set1_pd(-1.0);
    __m512d u = l2;
    const __m512d one = s->one;
    int32_t k;
    for (k = 0; k + 1 < steps; k += 2) {
        const __m512d u1 = _mm512_add_pd(u, one);
        const __mmask8 ma = _mm512_mask_cmp_pd_mask(live, u, h2, _CMP_LE_OQ);
        const __mmask8 mb = _mm512_mask_cmp_pd_mask(live, u1, h2, _CMP_LE_OQ);
        const __m512d ca = cost_of(s, tau_of(s, u), ma, nearest, boxed);
        const __m512d cb = cost_of(s, tau_of(s, u1), mb, nearest, boxed);
        const __mmask8 la = _mm512_cmp_pd_mask(ca, amin, _CMP_LT_OQ);
        const __mmask8 lb = _mm512_cmp_pd_mask(cb, bmin, _CMP_LT_OQ);
        amin = _mm512_mask_mov_pd(amin, la, ca);
        aidx = _mm512_mask_mov_pd(aidx, la, u);
        bmin = _mm512_mask_mov_pd(bmin, lb, cb);
        bidx = _mm512_mask_mov_pd(bidx, lb, u1);
        u = _mm512_add_pd(u1, one);
    }
    if (k < steps) {
        const __mmask8 ma = _mm512_mask_cmp_pd_mask(live, u, h2, _CMP_LE_OQ);
        const __m512d ca = cost_of(s, tau_of(s, u), ma, nearest, boxed);
        const __mmask8 la = _mm512_cmp_pd_mask(ca, amin, _CMP_LT_OQ);
        amin = _mm512_mask_mov_pd(amin, la, ca);
        aidx = _mm512_mask_mov_pd(aidx, la, u);
    }
    merge2(s, amin, aidx, bmin, bidx, vmin, vidx);
}

/* kern_intervals' interval of the nodes in s (rows_load, R->lo NULL),
 * with its operations: [lo, hi] holds every in-box control, and lo > hi
 * where no control reaches the box (kind 0: the scan then finds +inf and
 * -1, as dp.c writes for it).  A node kern_intervals would call
 * degenerate (kind 2: its box's alphas or q0 + q1 + q2 not finite) gets
 * every control instead, scanned with the lanes' (the reference's)
 * operations, so its result is the reference loop's over every control.
 * The row itself must be one of kern_intervals' row_ok (dp.c). */
TGT INL void rows_interval(const scan *s, __m512d th, __m512d *lod, __m512d *hid)
{
    const bcast *c = &s->c;
    const __m512d w = c->w, top = s->top, two = _mm512_set1_pd(2.0),
                  four = _mm512_set1_pd(4.0);
    const __m512d wdt = _mm512_mul_pd(w, c->dt);
    __m512d alo = _mm512_mul_pd(_mm512_sub_pd(c->wmin, w), s->idt);
    __m512d ahi = _mm512_mul_pd(_mm512_sub_pd(c->wmax, w), s->idt);
    const __m512d b0 = _mm512_mul_pd(_mm512_sub_pd(_mm512_sub_pd(c->thmin, th), wdt), s->ih2);
    const __m512d b1 = _mm512_mul_pd(_mm512_sub_pd(_mm512_sub_pd(c->thmax, th), wdt), s->ih2);
    __m512d m, A0, u0, u1;
    __mmask8 ok, e, any;
    /* b0 > alo ? b0 : alo, and b1 < ahi ? b1 : ahi (NaN: alo, ahi) */
    alo = _mm512_mask_mov_pd(alo, _mm512_cmp_pd_mask(b0, alo, _CMP_GT_OQ), b0);
    ahi = _mm512_mask_mov_pd(ahi, _mm512_cmp_pd_mask(b1, ahi, _CMP_LT_OQ), b1);
    ok = _mm512_cmp_pd_mask(_mm512_sub_pd(alo, alo), s->zero, _CMP_EQ_OQ) &
         _mm512_cmp_pd_mask(_mm512_sub_pd(ahi, ahi), s->zero, _CMP_EQ_OQ);
    {
        const __m512d qs = _mm512_add_pd(_mm512_add_pd(c->q0, c->q1), c->q2);
        ok &= _mm512_cmp_pd_mask(_mm512_sub_pd(qs, qs), s->zero, _CMP_EQ_OQ);
    }
    m = _mm512_mul_pd(s->half, _mm512_add_pd(alo, ahi));
    e = _mm512_cmp_pd_mask(alo, ahi, _CMP_GT_OQ);
    alo = _mm512_mask_mov_pd(alo, e, m);
    ahi = _mm512_mask_mov_pd(ahi, e, m);
    A0 = _mm512_mul_pd(_mm512_sub_pd(s->tau0, c->a0), c->ia1);
    u0 = _mm512_mul_pd(_mm512_sub_pd(alo, A0), s->iA1);
    u1 = _mm512_mul_pd(_mm512_sub_pd(ahi, A0), s->iA1);
    {
        /* u0 < u1 ? (u0, u1) : (u1, u0) */
        const __mmask8 lt = _mm512_cmp_pd_mask(u0, u1, _CMP_LT_OQ);
        m = _mm512_mask_mov_pd(u1, lt, u0);
        u1 = _mm512_mask_mov_pd(u0, lt, u1);
        u0 = m;
    }
    any = _mm512_cmp_pd_mask(u1, _mm512_sub_pd(s->zero, two), _CMP_GE_OQ) &
          _mm512_cmp_pd_mask(u0, _mm512_add_pd(top, two), _CMP_LE_OQ);
    /* clamped into [-4, nu + 3] (NaN to -4), then floor - 2 and ceil + 2 */
    {
        const __m512d lo4 = _mm512_sub_pd(s->zero, four), hi4 = _mm512_add_pd(top, four);
        u0 = _mm512_mask_mov_pd(lo4, _mm512_cmp_pd_mask(u0, lo4, _CMP_GE_OQ), u0);
        u0 = _mm512_mask_mov_pd(hi4, _mm512_cmp_pd_mask(u0, hi4, _CMP_LE_OQ), u0);
        u1 = _mm512_mask_mov_pd(lo4, _mm512_cmp_pd_mask(u1, lo4, _CMP_GE_OQ), u1);
        u1 = _mm512_mask_mov_pd(hi4, _mm512_cmp_pd_mask(u1, hi4, _CMP_LE_OQ), u1);
    }
    u0 = _mm512_sub_pd(rfloor(u0), two);
    u1 = _mm512_add_pd(rceil(u1), two);
    u0 = _mm512_max_pd(u0, s->zero);
    u1 = _mm512_min_pd(u1, top);
    any &= _mm512_cmp_pd_mask(u0, u1, _CMP_LE_OQ);
    /* kind 0: [0, -1]; kind 2: every control */
    u0 = _mm512_mask_mov_pd(s->zero, any, u0);
    u1 = _mm512_mask_mov_pd(_mm512_set1_pd(-1.0), any, u1);
    *lod = _mm512_mask_mov_pd(s->zero, ok, u0);
    *hid = _mm512_mask_mov_pd(top, ok, u1);
}

/* The lanes of nodes t0..t0+7 of R to scan: in the row, and of kind 1. */
TGT INL __mmask8 rows_valid(const kern_rows *R, int32_t t0)
{
    const __mmask8 in = tail(t0, R->n - 1);
    if (!R->kind)
        return in;
    return (__mmask8)_mm512_mask_cmpeq_epi32_mask(
        (__mmask16)in, _mm512_maskz_loadu_epi32((__mmask16)in, R->kind + t0),
        _mm512_set1_epi32(1));
}

/* Nodes t0..t0+7 of R into the scan's per-lane state. */
TGT INL void rows_load_nodes(const kern_rows *R, int32_t t0, __mmask8 valid, __m512d th,
                             scan *s)
{
    if (valid == 0xff) {
        /* a whole vector: plain loads, which on one Zen 4 ran some 2%
         * faster than the masked ones (in one process, alternate stages) */
        s->c.w = _mm512_loadu_pd(R->w + t0);
        s->c.a0 = _mm512_loadu_pd(R->a0 + t0);
        s->c.q0 = _mm512_loadu_pd(R->q0 + t0);
        s->c.q1 = _mm512_loadu_pd(R->q1 + t0);
    } else {
        s->c.w = _mm512_maskz_loadu_pd(valid, R->w + t0);
        s->c.a0 = _mm512_maskz_loadu_pd(valid, R->a0 + t0);
        s->c.q0 = _mm512_maskz_loadu_pd(valid, R->q0 + t0);
        s->c.q1 = _mm512_maskz_loadu_pd(valid, R->q1 + t0);
    }
    s->c.thw = _mm512_add_pd(th, _mm512_mul_pd(s->c.w, s->c.dt));
}

/* The same, and their [lo, hi] as doubles. */
TGT INL void rows_load(const kern_rows *R, int32_t t0, __mmask8 valid, __m512d th,
                       scan *s, __m512d *lod, __m512d *hid)
{
    rows_load_nodes(R, t0, valid, th, s);
    if (R->lo) {
        *lod = _mm512_cvtepi32_pd(
            _mm512_castsi512_si256(_mm512_maskz_loadu_epi32(valid, R->lo + t0)));
        *hid = _mm512_cvtepi32_pd(
            _mm512_castsi512_si256(_mm512_maskz_loadu_epi32(valid, R->hi + t0)));
    } else {
        rows_interval(s, th, lod, hid);
    }
}

/* The run search's bounds of a row's lane groups into wl, wh, wu (as
 * kern_rows_avx512's first pass): RUNS_CHUNK groups' set-ups at a time,
 * then their walks. */
#define RUNS_CHUNK 16
#define RUNS_POSTS 4
TGT INL void runs_rows(const kern_grid *K, scan *s, const kern_rows *R,
                       const runs_row *rr, __m512d th, double *wl, double *wh,
                       double *wu, int nearest)
{
    runs_vec rv[RUNS_CHUNK];
    int32_t c0, t0;
    for (c0 = 0; c0 < R->n; c0 += 8 * RUNS_CHUNK) {
        const int32_t c1 = R->n - c0 > 8 * RUNS_CHUNK ? c0 + 8 * RUNS_CHUNK : R->n;
        KP_NOW(kp0);
        for (t0 = c0; t0 < c1; t0 += 8) {
            const __mmask8 valid = rows_valid(R, t0);
            __m512d lod, hid;
            if (R->lo) {
                rows_load(R, t0, valid, th, s, &lod, &hid);
                runs_prep(K, s, rr, valid, lod, hid, &rv[(t0 - c0) / 8], nearest, 0);
            } else {
                /* the intervals from the run search's positions */
                rows_load_nodes(R, t0, valid, th, s);
                runs_prep(K, s, rr, valid, s->zero, s->zero, &rv[(t0 - c0) / 8], nearest, 1);
            }
            KP_N(vectors, 1);
            KP_N(vectors_runs, 1);
            KP_N(lanes, __builtin_popcount(valid));
            KP_N(lanes_runs, __builtin_popcount(valid));
        }
        {
            KP_NOW(kp1);
            KP_T(prep, kp0, kp1);
        }
        if (nearest && R->rwork) {
            /* RUNS_POSTS groups' walks, then their rests (independent,
             * so that the rests' latencies, an exact cost and a square
             * root, overlap): their runs in R->rwork, 64-byte aligned */
            runs_run(*const runb)[KERN_RUNS_MAX] =
                (runs_run(*)[KERN_RUNS_MAX])(void *)(((uintptr_t)R->rwork + 63u) & ~(uintptr_t)63u);
            runs_p1 st[RUNS_POSTS];
            int32_t g0, g;
            for (g0 = c0; g0 < c1; g0 += 8 * RUNS_POSTS) {
                const int32_t g1 = c1 - g0 > 8 * RUNS_POSTS ? g0 + 8 * RUNS_POSTS : c1;
                for (t0 = g0, g = 0; t0 < g1; t0 += 8, g++) {
                    const __mmask8 valid = rows_valid(R, t0);
                    rows_load_nodes(R, t0, valid, th, s);
                    runs_walk_x(K, s, rr, &rv[(t0 - c0) / 8], NULL, NULL, NULL, 1, 1, &st[g],
                                runb[g]);
                }
                for (t0 = g0, g = 0; t0 < g1; t0 += 8, g++) {
                    const __mmask8 valid = rows_valid(R, t0);
                    __m512d l2, h2, ub;
                    rows_load_nodes(R, t0, valid, th, s);
                    runs_walk_x(K, s, rr, &rv[(t0 - c0) / 8], &l2, &h2, &ub, 1, 2, &st[g],
                                runb[g]);
                    _mm512_storeu_pd(wl + t0, l2);
                    _mm512_storeu_pd(wh + t0, h2);
                    _mm512_storeu_pd(wu + t0, ub);
                }
            }
        } else
        for (t0 = c0; t0 < c1; t0 += 8) {
            const __mmask8 valid = rows_valid(R, t0);
            __m512d l2, h2, ub;
            rows_load_nodes(R, t0, valid, th, s);
            runs_walk(K, s, rr, &rv[(t0 - c0) / 8], &l2, &h2, &ub, nearest);
            _mm512_storeu_pd(wl + t0, l2);
            _mm512_storeu_pd(wh + t0, h2);
            _mm512_storeu_pd(wu + t0, ub);
        }
    }
}

/* In two passes over the row: every group's bound first (independent
 * groups, so that their latencies overlap), then every group's scan. */
TGT void kern_rows_avx512(const kern_grid *K, const double *V, const kern_rows *R,
                          double *best, int32_t *arg)
{
    scan s;
    int32_t t0;
    const __m512d th = _mm512_set1_pd(R->th);
    double *const wl = R->work, *const wh = R->work + ((R->n + 7) & ~7);
    /* the cost every control outside [l2, h2] exceeds (the tests read it) */
    double *const wu = R->work + 2 * ((R->n + 7) & ~7);
    runs_row rr;
    memset(&rr, 0, sizeof rr);
    scan_grid(K, V, &s);
    s.c.ia1 = _mm512_set1_pd(R->inv_a1);
    s.c.q2 = _mm512_set1_pd(R->q2);
    s.idt = _mm512_set1_pd(K->idt);
    s.iq2 = _mm512_set1_pd(1.0 / R->q2);
    s.a1 = _mm512_set1_pd(1.0 / R->inv_a1);
    s.tau0 = _mm512_set1_pd(K->tau[0]);
    s.hu = _mm512_set1_pd(K->hu);
    s.ih2 = _mm512_set1_pd(K->ihalf_dt2);
    s.iA1 = _mm512_set1_pd(R->inv_A1);
    s.top = _mm512_set1_pd((double)(K->nu - 1));
    KP_NOW(kpr0);
    if (K->runs && (K->interp == JDT_INTERP_NEAREST || K->C))
        runs_setup(K, R, &rr);
    KP_N(rows_n, 1);
    KP_N(rows_runs, K->runs && rr.ok && !K->B);
    if (K->runs && rr.ok && !K->B) {
        /* the run search alone */
        if (K->interp == JDT_INTERP_NEAREST)
            runs_rows(K, &s, R, &rr, th, wl, wh, wu, 1);
        else
            runs_rows(K, &s, R, &rr, th, wl, wh, wu, 0);
    } else
    for (t0 = 0; t0 < R->n; t0 += 8) {
        const __mmask8 valid = rows_valid(R, t0);
        __m512d lod, hid, av, u0, b0, l2, h2, ub;
        KP_NOW(kpv0);
        KP_N(vectors, 1);
        KP_N(lanes, __builtin_popcount(valid));
        rows_load(R, t0, valid, th, &s, &lod, &hid);
        if (K->B || K->vlow) {
            /* the control nearest P's vertex, clamped into [lo, hi] */
            av = _mm512_mul_pd(_mm512_sub_pd(s.zero, s.c.q1),
                               _mm512_mul_pd(_mm512_set1_pd(0.5), s.iq2));
            u0 = _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(av, s.a1), s.c.a0),
                                             s.tau0),
                               _mm512_set1_pd(K->ihu));
            u0 = _mm512_roundscale_pd(u0, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
            u0 = _mm512_max_pd(_mm512_min_pd(u0, hid), lod);
            b0 = cost_of(&s, tau_of(&s, u0), valid, K->interp == JDT_INTERP_NEAREST, 0);
            rows_bound(K, &s, R, valid, lod, hid, av, u0, b0, &l2, &h2);
            ub = b0;
            if (K->runs && rr.ok) {
                /* the run search over the band bound's survivors */
                const __mmask8 some = _mm512_mask_cmp_pd_mask(valid, l2, h2, _CMP_LE_OQ);
                __m512d l3, h3, u3;
                if (K->interp == JDT_INTERP_NEAREST)
                    runs_bound(K, &s, &rr, some, l2, h2, &l3, &h3, &u3, 1);
                else
                    runs_bound(K, &s, &rr, some, l2, h2, &l3, &h3, &u3, 0);
                l2 = _mm512_mask_mov_pd(l2, some, l3);
                h2 = _mm512_mask_mov_pd(h2, some, h3);
                ub = _mm512_min_pd(ub, u3);
            }
        } else {
            l2 = lod;
            h2 = hid;
            ub = s.inf;
        }
        _mm512_storeu_pd(wl + t0, l2);
        _mm512_storeu_pd(wh + t0, h2);
        _mm512_storeu_pd(wu + t0, ub);
        {
            KP_NOW(kpv1);
            KP_T(band, kpv0, kpv1);
        }
    }
    KP_NOW(kps0);
    __m512d rmin = s.inf;
    for (t0 = 0; t0 < R->n; t0 += 8) {
        const __mmask8 valid = rows_valid(R, t0);
        const __m512d l2 = _mm512_loadu_pd(wl + t0), h2 = _mm512_loadu_pd(wh + t0);
        const __m512d u = _mm512_loadu_pd(wu + t0);
        /* a lane whose one surviving control is the one its finite U was
         * costed at (both bounds put that control in [l2, h2]): U is its
         * minimum, with the same operations as a scan's */
        const __mmask8 one = (__mmask8)(valid & _mm512_cmp_pd_mask(l2, h2, _CMP_EQ_OQ) &
                                        _mm512_cmp_pd_mask(u, s.inf, _CMP_LT_OQ));
        const __mmask8 live = (__mmask8)(valid & ~one & _mm512_cmp_pd_mask(l2, h2, _CMP_LE_OQ));
        __m512d vmin = _mm512_mask_mov_pd(s.inf, one, u),
                          vidx = _mm512_mask_mov_pd(_mm512_set1_pd(-1.0), one, l2);
        KP_N(lanes_one, __builtin_popcount(one));
        if (live) {
#if defined(JDT_KERN_PROFILE)
            {
                double L[8], H[8];
                int q;
                _mm512_storeu_pd(L, l2);
                _mm512_storeu_pd(H, h2);
                for (q = 0; q < 8; q++)
                    if ((live >> q) & 1)
                        KP_N(controls_scanned, H[q] - L[q] + 1.0);
                KP_N(vectors_scanned, 1);
                KP_N(lanes_scanned, __builtin_popcount(live));
            }
#endif
            /* every live lane scans the union of the lanes' intervals:
             * the controls past its own cost more than its U (b0, or the
             * run search's cost), so they change neither its minimum nor
             * which index reaches it */
            rows_load_nodes(R, t0, valid, th, &s);
#ifdef JDT_KERNEL_ON_AVX2
            runs_scan_avx2(&s, live, l2, h2, K->interp == JDT_INTERP_NEAREST, &vmin, &vidx);
            goto store;
#else
            const int32_t klo = (int32_t)_mm512_mask_reduce_min_pd(live, l2);
            const int32_t khi = (int32_t)_mm512_mask_reduce_max_pd(live, h2);
            __m512d P, x, y;
            __mmask8 boxed;
            {
                /* lanes far apart (the run search leaves a few controls a
                 * lane): each lane its own controls */
                const int32_t steps = 1 + (int32_t)_mm512_mask_reduce_max_pd(live, _mm512_sub_pd(h2, l2));
                if (steps < khi - klo + 1) {
                    boxed = lanes(tau_of(&s, l2), live, &s.c, &P, &x, &y, 0);
                    boxed &= lanes(tau_of(&s, h2), live, &s.c, &P, &x, &y, 0);
                    if (boxed == live) {
                        if (K->interp == JDT_INTERP_NEAREST)
                            lanes_loop(&s, live, l2, h2, steps, 1, 1, &vmin, &vidx);
                        else
                            lanes_loop(&s, live, l2, h2, steps, 0, 1, &vmin, &vidx);
                    } else if (K->interp == JDT_INTERP_NEAREST) {
                        lanes_loop(&s, live, l2, h2, steps, 1, 0, &vmin, &vidx);
                    } else {
                        lanes_loop(&s, live, l2, h2, steps, 0, 0, &vmin, &vidx);
                    }
                    goto store;
                }
            }
            /* every live lane's successors of klo and khi in the box: so
             * are those between (the successor moves monotonically along
             * a line, the box is convex), and the box test can go */
            boxed = lanes(_mm512_set1_pd(s.tau[klo]), live, &s.c, &P, &x, &y, 0);
            boxed &= lanes(_mm512_set1_pd(s.tau[khi]), live, &s.c, &P, &x, &y, 0);
            if (boxed == live) {
                if (K->interp == JDT_INTERP_NEAREST)
                    rows_loop(&s, live, klo, khi, 1, 1, &vmin, &vidx);
                else
                    rows_loop(&s, live, klo, khi, 0, 1, &vmin, &vidx);
            } else if (K->interp == JDT_INTERP_NEAREST) {
                rows_loop(&s, live, klo, khi, 1, 0, &vmin, &vidx);
            } else {
                rows_loop(&s, live, klo, khi, 0, 0, &vmin, &vidx);
            }
#endif
        }
    store:
        if (valid == 0xff) {
            /* whole vectors with plain stores, which the caller's loads
             * of them can forward from (masked stores cannot) */
            _mm512_storeu_pd(best + t0, vmin);
            _mm256_storeu_si256((__m256i *)(void *)(arg + t0), _mm512_cvttpd_epi32(vidx));
        } else {
            _mm512_mask_storeu_pd(best + t0, valid, vmin);
            _mm512_mask_storeu_epi32(arg + t0, (__mmask16)valid,
                                     _mm512_castsi256_si512(_mm512_cvttpd_epi32(vidx)));
        }
        /* the row's least (kern_min's: a NaN, none expected, is passed over) */
        rmin = _mm512_mask_mov_pd(rmin, (__mmask8)(valid & _mm512_cmp_pd_mask(vmin, rmin, _CMP_LT_OQ)),
                                  vmin);
    }
    if (R->vmin)
        *R->vmin = R->kind ? NAN : _mm512_reduce_min_pd(rmin);
    {
        KP_NOW(kpr1);
        KP_T(scan, kps0, kpr1);
        KP_T(rows, kpr0, kpr1);
#if defined(JDT_KERN_PROFILE)
        kp_flush();
#endif
    }
}
#else
typedef int kernel_avx512_empty; /* ISO C: a translation unit is not empty */
#endif
