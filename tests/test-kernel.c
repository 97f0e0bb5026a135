/*
 * test-kernel.c - white-box check of the solver's control-scan kernels.
 *
 * kern_scan (every ISA this CPU runs) is compared with a plain scalar loop
 * written here from the documented rule: cost(u) = dt P(alpha_u) +
 * V(successor), +inf outside the box, the lowest u of the minimum wins.
 * The tables are built to tie: V takes few distinct values and P is often
 * constant (q1 = q2 = 0), so many controls share the minimum exactly, and
 * the intervals have every length mod 8 (masked tails).  The eight-lane
 * kernel also runs with its window-minimum table (built here from V by
 * the definition), whose pruning must not change a bit either; rounds
 * with P symmetric about its vertex put equal costs in different chunks.
 */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <check.h>
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static unsigned long long rng = 0x9e3779b97f4a7c15ull;
static double urand(double a, double b)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return a + (b - a) * (double)(rng >> 11) / 9007199254740992.0;
}

/* The round count of a test: a tenth under valgrind (the valgrind test
 * setup sets JDT_TEST_QUICK), where only memory errors are sought. */
static int rounds(int n)
{
    const char *e = getenv("JDT_TEST_QUICK");
    return e && *e ? n / 10 : n;
}

/* kern_rows.rwork for the rows that take it */
static double test_rwork[KERN_RWORK];

static double blend(double a, double b, double fr)
{
    if (fr <= 0.0)
        return a;
    if (fr >= 1.0)
        return b;
    return (1.0 - fr) * a + fr * b;
}

/* The eight-lane build JDT_KERNEL names (avx2, avx512, avx512sg), or -1
 * where it names none of them. */
static int named_isa(void)
{
    const char *e = getenv("JDT_KERNEL");
    return !e                           ? -1
           : strcmp(e, "avx2") == 0     ? KERN_ISA_AVX2
           : strcmp(e, "avx512") == 0   ? KERN_ISA_AVX512
           : strcmp(e, "avx512sg") == 0 ? KERN_ISA_AVX512SG
                                        : -1;
}

/* The eight-lane kernel these tests run: the CPU's best
 * (kernel_avx512.c on AVX-512, with its gathers as loads on AMD,
 * kernel_avx512sg.c; its AVX2 build kernel_avx2.c on AVX2), or the build
 * JDT_KERNEL names where the CPU runs it; -1 where there is none (the
 * portable kernel alone). */
static int lanes8(void)
{
    static int isa = -2;
    if (isa == -2) {
        const int n = named_isa();
        isa = n >= 0 && kern_isa_runs(n) ? n : kern_isa();
        if (!kern_isa_lanes8(isa))
            isa = -1;
    }
    return isa;
}

static const char *isa_name(int isa)
{
    return isa == KERN_ISA_AVX512     ? "AVX-512"
           : isa == KERN_ISA_AVX512SG ? "AVX-512, gathers as loads"
           : isa == KERN_ISA_AVX2     ? "AVX2"
                                      : "portable";
}

/* The box of a kernel grid: theta3 [thmin, thmax] with 1 / step ihth,
 * dtheta3 [wmin, wmax] with ihw. */
static void set_box(kern_grid *K, double thmin, double thmax, double ihth,
                    double wmin, double wmax, double ihw)
{
    K->thmin = thmin;
    K->thmax = thmax;
    K->ihth = ihth;
    K->wmin = wmin;
    K->wmax = wmax;
    K->ihw = ihw;
}

/* The binary grid of the run search's hand-built tests (box set by
 * set_box): dt 1/2, controls tau[u] = -10 + u / 4, the AVX-512 kernel
 * with the run search. */
static void binary_runs_grid(kern_grid *K, double *tau, int32_t nth, int32_t nw, int32_t nu)
{
    int32_t u;
    K->nth = nth;
    K->nw = nw;
    K->nu = nu;
    K->dt = 0.5;
    K->half_dt2 = 0.125;
    K->idt = 2.0;
    K->ihalf_dt2 = 8.0;
    for (u = 0; u < nu; u++)
        tau[u] = -10.0 + (double)u * 0.25;
    K->tau = tau;
    K->ihu = 4.0;
    K->hu = 0.25;
    K->isa = lanes8() >= 0 ? lanes8() : KERN_ISA_PORTABLE;
    K->runs = 1;
}

/* Node t of a row, as the rule takes it. */
static kern_node rows_node(const kern_rows *R, int32_t t)
{
    kern_node nd;
    memset(&nd, 0, sizeof nd);
    nd.th = R->th;
    nd.w = R->w[t];
    nd.a0 = R->a0[t];
    nd.inv_a1 = R->inv_a1;
    nd.q[0] = R->q0[t];
    nd.q[1] = R->q1[t];
    nd.q[2] = R->q2;
    return nd;
}

/* The rule, scalar and branchy, independent of kernel.c's loops. */
static int32_t oracle(const kern_grid *K, const double *V, const kern_node *n,
                      int32_t lo, int32_t hi, double *best)
{
    int32_t u, arg = -1;
    *best = INFINITY;
    for (u = lo; u <= hi; u++) {
        const double alpha = (K->tau[u] - n->a0) * n->inv_a1;
        const double P = n->q[0] + alpha * (n->q[1] + alpha * n->q[2]);
        const double th = n->th + n->w * K->dt + alpha * K->half_dt2;
        const double w = n->w + alpha * K->dt;
        double v, c;
        if (!(th >= K->thmin && th <= K->thmax && w >= K->wmin && w <= K->wmax))
            continue;
        if (K->interp == JDT_INTERP_NEAREST) {
            int32_t i = (int32_t)((th - K->thmin) * K->ihth + 0.5);
            int32_t j = (int32_t)((w - K->wmin) * K->ihw + 0.5);
            if (i > K->nth - 1)
                i = K->nth - 1;
            if (j > K->nw - 1)
                j = K->nw - 1;
            v = V[i * K->nw + j];
        } else {
            const double x = (th - K->thmin) * K->ihth, y = (w - K->wmin) * K->ihw;
            int32_t i = (int32_t)x, j = (int32_t)y;
            double fx, fy;
            if (i > K->nth - 2)
                i = K->nth - 2;
            if (j > K->nw - 2)
                j = K->nw - 2;
            fx = x - i;
            fy = y - j;
            fx = fx < 0 ? 0 : fx > 1 ? 1 : fx;
            fy = fy < 0 ? 0 : fy > 1 ? 1 : fy;
            v = blend(blend(V[i * K->nw + j], V[i * K->nw + j + 1], fy),
                      blend(V[(i + 1) * K->nw + j], V[(i + 1) * K->nw + j + 1], fy),
                      fx);
        }
        c = K->dt * P + v;
        if (c < *best) {
            *best = c;
            arg = u;
        }
    }
    return arg;
}

/* The first node t of row R whose kernel result (best[t], arg[t]) is not
 * the rule's over [lo[t], hi[t]] (*b, *bb), or -1. */
static int32_t row_disagrees(const kern_grid *K, const double *V, const kern_rows *R,
                             const int32_t *lo, const int32_t *hi, const double *best,
                             const int32_t *arg, int32_t *b, double *bb)
{
    int32_t t;
    for (t = 0; t < R->n; t++) {
        const kern_node nd = rows_node(R, t);
        *b = oracle(K, V, &nd, lo[t], hi[t], bb);
        if (!(arg[t] == *b && memcmp(&best[t], bb, sizeof *bb) == 0))
            return t;
    }
    return -1;
}

/* Whether this CPU runs an eight-lane kernel (lanes8); if not, says
 * which test does not run. */
static int have_lanes8(const char *test)
{
    if (lanes8() >= 0)
        return 1;
    fprintf(stderr, "kernel: no eight-lane kernel here (AVX-512 or AVX2): %s not run\n", test);
    return 0;
}

/* [*lo, *hi] widened to every control whose successor from (th, w)
 * lies in K's box, as the rule tests it (kern_rows' contract). */
static void hold_inbox(const kern_grid *K, double th0, double inv_a1, double w, double a0,
                       int32_t *lo, int32_t *hi)
{
    int32_t u;
    for (u = 0; u < K->nu; u++) {
        const double alpha = (K->tau[u] - a0) * inv_a1;
        const double th = th0 + w * K->dt + alpha * K->half_dt2;
        const double ww = w + alpha * K->dt;
        if (th >= K->thmin && th <= K->thmax && ww >= K->wmin && ww <= K->wmax) {
            *lo = u < *lo ? u : *lo;
            *hi = u > *hi ? u : *hi;
        }
    }
}

/* W[i nw + j] = min V over the win x win nodes from (i, j). */
static void window_min(const double *V, int32_t nth, int32_t nw, int win,
                       double *W)
{
    int32_t i, j, a, b;
    for (i = 0; i + win <= nth; i++)
        for (j = 0; j + win <= nw; j++) {
            double m = INFINITY;
            for (a = 0; a < win; a++)
                for (b = 0; b < win; b++)
                    if (V[(i + a) * nw + j + b] < m)
                        m = V[(i + a) * nw + j + b];
            W[i * nw + j] = m;
        }
}

START_TEST(scan_matches_rule)
{
    enum { NTH = 23, NW = 17, NU = 61 };
    static double V[NTH * NW], W[NTH * NW], tau[NU], out[NU];
    int isa, round, ties = 0, checked = 0;
    for (round = 0; round < 4000; round++) {
        kern_grid K;
        kern_node n;
        int32_t lo, hi, u, a, b;
        double ba, bb;
        const int levels = 1 + (int)urand(0, 4);
        for (u = 0; u < NTH * NW; u++) /* few values, some +inf */
            V[u] = urand(0, 1) < 0.1 ? INFINITY : (double)(int)urand(0, levels);
        K.thmin = -1.0;
        K.thmax = 1.0;
        K.wmin = -2.0;
        K.wmax = 2.0;
        K.ihth = 1.0 / ((K.thmax - K.thmin) / (NTH - 1));
        K.ihw = 1.0 / ((K.wmax - K.wmin) / (NW - 1));
        K.dt = exp(urand(log(0.001), log(0.2)));
        K.half_dt2 = 0.5 * K.dt * K.dt;
        K.nth = NTH;
        K.nw = NW;
        K.interp = round % 2 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST;
        for (u = 0; u < NU; u++)
            tau[u] = -10.0 + (double)u * (20.0 / (NU - 1));
        K.tau = tau;
        K.ihu = (NU - 1) / 20.0;
        K.W = NULL;
        window_min(V, NTH, NW, KERN_WIN(K.interp), W);
        n.th = urand(-1.0, 1.0);
        n.w = urand(-2.0, 2.0);
        n.a0 = urand(-3, 3);
        n.inv_a1 = 1.0 / (urand(0, 1) < 0.5 ? urand(0.05, 1) : -urand(0.05, 1));
        n.q[0] = urand(0, 5);
        if (urand(0, 1) < 0.4) {
            n.q[1] = n.q[2] = 0.0; /* P constant: ties everywhere */
        } else if (urand(0, 1) < 0.5) {
            n.a0 = 0.0; /* P symmetric in u about the middle control */
            n.q[1] = 0.0;
            n.q[2] = urand(0.01, 2);
        } else {
            n.q[2] = urand(0.01, 2);
            n.q[1] = urand(-2, 2);
        }
        lo = (int32_t)urand(0, NU);
        hi = lo + (int32_t)urand(0, NU - lo);
        if (hi > NU - 1)
            hi = NU - 1;
        b = oracle(&K, V, &n, lo, hi, &bb);
        for (isa = 0; isa < 3; isa++) {
            if (isa == 2 && lanes8() < 0)
                break;
            K.isa = isa && lanes8() >= 0 ? lanes8() : KERN_ISA_PORTABLE;
            K.W = isa == 2 ? W : NULL;
            a = kern_scan(&K, V, &n, lo, hi, out, &ba);
            ck_assert_msg(a == b, "round %d isa %d: index %d, rule %d", round,
                          K.isa, a, b);
            ck_assert_msg(memcmp(&ba, &bb, sizeof ba) == 0,
                          "round %d isa %d: cost %.17g, rule %.17g", round,
                          K.isa, ba, bb);
            checked++;
        }
        if (b >= 0) {
            for (u = b + 1; u <= hi; u++) /* was the minimum shared? */
                if (oracle(&K, V, &n, u, u, &ba) >= 0 && ba == bb) {
                    ties++;
                    break;
                }
        }
    }
    fprintf(stderr, "kernel: %d scans checked (this CPU's best kernel: %s), "
                    "%d with a tied minimum\n",
            checked, isa_name(lanes8()),
            ties);
    ck_assert_int_gt(ties, 200);
}
END_TEST

/* Pruning and exact ties: with dt, tau, a0 and alpha on binary grids, dt P
 * and V are small exact sums, so a control in a chunk the kernel may prune
 * often ties the vertex chunk's best exactly, and one at a lower index
 * must win.  A bound without its margin that prunes on equality fails
 * this test. */
START_TEST(prune_keeps_exact_ties)
{
    enum { NTH = 9, NW = 17, NU = 81 };
    static double V[NTH * NW], W[NTH * NW], tau[NU], out[NU];
    int round, checked = 0, ties = 0, batched = 0;
    if (lanes8() < 0) {
        fprintf(stderr, "kernel: no eight-lane kernel here (CPU or build), pruning not run\n");
        return;
    }
    for (round = 0; round < 20000; round++) {
        kern_grid K;
        kern_node n;
        int32_t lo, hi, u, a, b;
        double ba, bb, bu;
        for (u = 0; u < NTH * NW; u++)
            V[u] = (double)(int)urand(0, 3);
        set_box(&K, -1.0, 1.0, 4.0, -8.0, 8.0, 1.0);
        K.dt = urand(0, 1) < 0.5 ? 0.125 : 0.0625;
        K.half_dt2 = 0.5 * K.dt * K.dt;
        K.nth = NTH;
        K.nw = NW;
        K.interp = round % 2 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST;
        for (u = 0; u < NU; u++)
            tau[u] = -10.0 + (double)u * 0.25;
        K.tau = tau;
        K.ihu = 4.0;
        window_min(V, NTH, NW, KERN_WIN(K.interp), W);
        n.th = 0.25 * (double)(int)urand(-3, 4);
        n.w = (double)(int)urand(-6, 7);
        n.a0 = -10.0 + 0.25 * (double)(int)urand(0, NU);
        n.inv_a1 = (urand(0, 1) < 0.5 ? 1.0 : -1.0) * (urand(0, 1) < 0.5 ? 1.0 : 2.0);
        n.q[0] = 0.0;
        n.q[1] = 0.0;
        n.q[2] = urand(0, 1) < 0.5 ? 16.0 : 32.0;
        if (round % 3 == 2) {
            /* P convex but flat to rounding: costs tie across chunks,
             * and the vertex chunk must not win a tie it comes after */
            n.q[0] = (double)(int)urand(0, 3);
            n.q[2] = 1e-40;
        }
        lo = (int32_t)urand(0, 20);
        hi = NU - 1 - (int32_t)urand(0, 20);
        b = oracle(&K, V, &n, lo, hi, &bb);
        K.isa = lanes8();
        K.W = W;
        a = kern_scan(&K, V, &n, lo, hi, out, &ba);
        ck_assert_msg(a == b, "round %d: index %d, rule %d", round, a, b);
        ck_assert_msg(memcmp(&ba, &bb, sizeof ba) == 0,
                      "round %d: cost %.17g, rule %.17g", round, ba, bb);
        checked++;
        if (b >= 0)
            for (u = b + 1; u <= hi; u++)
                if (oracle(&K, V, &n, u, u, &bu) >= 0 && bu == bb) {
                    ties++;
                    break;
                }
        {
            /* the batch entry point (dp.c's rows): this node and three
             * others of the same grid, each as the rule says */
            kern_node nb[4];
            int32_t blo[4], bhi[4], barg[4], t;
            double bbest[4], work[64];
            uint32_t mask[4];
            for (t = 0; t < 4; t++) {
                nb[t] = n;
                if (t) {
                    nb[t].w = (double)(int)urand(-6, 7);
                    nb[t].a0 = -10.0 + 0.25 * (double)(int)urand(0, NU);
                }
                blo[t] = t ? (int32_t)urand(0, 20) : lo;
                bhi[t] = t ? NU - 1 - (int32_t)urand(0, 20) : hi;
            }
            kern_scan_batch(&K, V, nb, blo, bhi, 4, bbest, barg, out, work, mask);
            for (t = 0; t < 4; t++) {
                b = oracle(&K, V, &nb[t], blo[t], bhi[t], &bb);
                ck_assert_msg(barg[t] == b && memcmp(&bbest[t], &bb, sizeof bb) == 0,
                              "round %d batch node %d: index %d cost %.17g, rule %d %.17g",
                              round, t, barg[t], bbest[t], b, bb);
                batched++;
            }
        }
    }
    fprintf(stderr, "kernel: %d pruned scans checked, %d with a tied minimum, "
                    "%d in batches\n",
            checked, ties, batched);
    ck_assert_int_gt(ties, 40);
}
END_TEST

/* dp.c's window table (kern_window, row by row) equals the definition. */
START_TEST(window_rows_match_definition)
{
    enum { MAXN = 19 };
    static double V[MAXN * MAXN], W[MAXN * MAXN], row[MAXN];
    int round;
    for (round = 0; round < 2000; round++) {
        const int32_t nth = 3 + (int32_t)urand(0, MAXN - 3);
        const int32_t nw = 3 + (int32_t)urand(0, MAXN - 3);
        const int32_t win = round % 2 ? 3 : 2;
        int32_t i, j;
        for (i = 0; i < nth * nw; i++)
            V[i] = urand(0, 1) < 0.2 ? INFINITY : urand(-5, 5);
        window_min(V, nth, nw, win, W);
        for (i = 0; i + win <= nth; i++) {
            kern_window(V, nw, win, i, row);
            for (j = 0; j + win <= nw; j++)
                ck_assert_msg(memcmp(&row[j], &W[i * nw + j], sizeof row[j]) == 0,
                              "round %d (%d x %d, win %d) at (%d, %d): %.17g, "
                              "definition %.17g",
                              round, nth, nw, win, i, j, row[j], W[i * nw + j]);
        }
    }
}
END_TEST

/* B[i nw + j] = min V over rows [i, i + rows) and columns [j, j + cols),
 * both cut at the grid's edge. */
static void band_min(const double *V, int32_t nth, int32_t nw, int rows,
                     int cols, double *B)
{
    int32_t i, j, a, b;
    for (i = 0; i < nth; i++)
        for (j = 0; j < nw; j++) {
            double m = INFINITY;
            for (a = i; a < i + rows && a < nth; a++)
                for (b = j; b < j + cols && b < nw; b++)
                    if (V[a * nw + b] < m)
                        m = V[a * nw + b];
            B[i * nw + j] = m;
        }
}

/* kern_grid.RM by its definition: level l, row i holds the least V over
 * rows [i, i + 2^l) and every column; rows with no window of 2^l rows
 * hold a high poison (1e300), so that a read of one is caught. */
static void row_min_levels(const double *V, int32_t nth, int32_t nw, double *RM)
{
    int l;
    int32_t i, a, j;
    for (l = 0; l <= KERN_RM_TOP; l++)
        for (i = 0; i < nth; i++) {
            double m = 1e300;
            if (i + (1 << l) <= nth) {
                m = INFINITY;
                for (a = i; a < i + (1 << l); a++)
                    for (j = 0; j < nw; j++)
                        m = V[a * nw + j] < m ? V[a * nw + j] : m;
            }
            RM[l * nth + i] = m;
        }
}

/* x moved by up to 3 ulps either way. */
static double ulps(double x)
{
    int k = (int)urand(-3, 4);
    for (; k > 0; k--)
        x = nextafter(x, INFINITY);
    for (; k < 0; k++)
        x = nextafter(x, -INFINITY);
    return x;
}

/* The controls of [lo, hi] whose successor's position (as the lookup
 * rounds it) lies within 1e-9 of a half-integer (nearest) or an integer
 * (bilinear) on an axis: where the node or the cell changes. */
static long long edge_controls(const kern_grid *K, const kern_node *n, int32_t lo,
                               int32_t hi)
{
    long long c = 0;
    int32_t u;
    for (u = lo; u <= hi; u++) {
        const double alpha = (K->tau[u] - n->a0) * n->inv_a1;
        const double x = (n->th + n->w * K->dt + alpha * K->half_dt2 - K->thmin) * K->ihth;
        const double y = (n->w + alpha * K->dt - K->wmin) * K->ihw;
        const double h = K->interp == JDT_INTERP_NEAREST ? 0.5 : 0.0;
        const double fx = x + h - floor(x + h), fy = y + h - floor(y + h);
        c += fx < 1e-9 || fx > 1.0 - 1e-9 || fy < 1e-9 || fy > 1.0 - 1e-9;
    }
    return c;
}

/* Whether control b's minimum lies inside a run of one cell (b - 1 and
 * b + 1 read it too, and cost more) whose blend's curvature along the
 * run, D bt bw, is below minus half of dt P's, dc: where the run search's
 * tight bound must not take the run's ends for its least value. */
static int saddle_minimum(const kern_grid *K, const double *V, const kern_node *n,
                          int32_t b, double hu)
{
    int32_t u, ci = -1, cj = -1;
    double c[3], D, bt, bw, dc;
    for (u = b - 1; u <= b + 1; u++) {
        const double alpha = (K->tau[u] - n->a0) * n->inv_a1;
        const double x = (n->th + n->w * K->dt + alpha * K->half_dt2 - K->thmin) * K->ihth;
        const double y = (n->w + alpha * K->dt - K->wmin) * K->ihw;
        int32_t i = (int32_t)floor(x), j = (int32_t)floor(y);
        i = i > K->nth - 2 ? K->nth - 2 : i;
        j = j > K->nw - 2 ? K->nw - 2 : j;
        if (u > b - 1 && (i != ci || j != cj))
            return 0;
        ci = i;
        cj = j;
        if (oracle(K, V, n, u, u, &c[u - b + 1]) < 0)
            return 0;
    }
    if (!(c[1] < c[0] && c[1] < c[2]) || ci < 0 || cj < 0)
        return 0;
    D = V[ci * K->nw + cj] - V[ci * K->nw + cj + 1] - V[(ci + 1) * K->nw + cj] +
        V[(ci + 1) * K->nw + cj + 1];
    bt = K->half_dt2 * hu * n->inv_a1 * K->ihth;
    bw = K->dt * hu * n->inv_a1 * K->ihw;
    dc = K->dt * n->q[2] * (hu * n->inv_a1) * (hu * n->inv_a1);
    return D * bt * bw < -0.5 * dc;
}

/* kern_rows_scan (a lane a node: without a bound, with the band bound, the
 * run search over its survivors and the run search alone, on every ISA
 * this CPU runs) against the rule, node by node.  Half the rounds
 * are binary-exact (dt, tau, a0, alpha on binary grids: dt P and V are
 * small exact sums, so controls the bound may drop often tie the best
 * exactly, and a lower index must win), a third of those with P flat to
 * rounding and a quarter a few ulps off the grid; the others have
 * real-valued grids with +inf in V and successors leaving the box.  V is
 * high but for sparse low nodes, so a band lookup that misses a row or
 * column, or a run given the wrong node, is often caught.  Rows have 1 to
 * 19 nodes (masked tails) and each node its own random interval, widened
 * to hold every in-box control (the contract dp.c's node_interval keeps);
 * half of them mark some nodes as not to be scanned (kind != 1), which
 * must stay untouched.  With edges 1 every round is binary, moved a few
 * ulps; with edges 2 (saddles) every round is real-valued and bilinear,
 * with V a checkerboard on a slope, whose cells' blends curve against P
 * (the run search's tight bound: concave, weakly or fully convex). */
static void rows_rounds(int nround, int edges)
{
    enum { NTH = 9, NW = 33, NU = 81, NMAX = 19 };
    /* Bn after B in one table, as dp.c lays them out */
    static double V[NTH * NW], BB[2 * NTH * NW], CC[NTH * NW], RM[(KERN_RM_TOP + 1) * NTH],
        tau[NU], out[NU];
    double *const B = BB, *const Bn = BB + NTH * NW;
    int round, checked = 0, ties = 0, pruned = 0, runs_rows = 0, near_rows = 0, curved = 0,
        own = 0, sruns = 0, sruns_left = 0, sruns_all = 0;
    long long sruns_edge = 0;
    long long inbox_w = 0, surv_w = 0, inbox_r = 0, surv_r = 0, inbox_a = 0, surv_a = 0,
              inbox_m = 0, surv_m = 0, edge = 0;
    for (round = 0; round < nround; round++) {
        const int exact = edges == 1 || (edges == 0 && round % 2 == 0);
        kern_grid K;
        kern_rows R;
        double w[NMAX], a0[NMAX], q0[NMAX], q1[NMAX], best[NMAX], work[3 * (NMAX + 7)];
        int32_t lo[NMAX], hi[NMAX], arg[NMAX], kind[NMAX], n, t, u;
        int isa, band;
        double hu, V_A = 0.0;
        memset(&R, 0, sizeof R);
        /* odd rounds: the run search's scratch, walks before their rests */
        R.rwork = (round & 1) ? test_rwork : NULL;
        memset(&K, 0, sizeof K);
        K.interp = edges == 2 || (edges ? round / 3 : round / 2) % 2 ? JDT_INTERP_BILINEAR
                                                                    : JDT_INTERP_NEAREST;
        K.thmin = -1.0;
        K.thmax = 1.0;
        K.nth = NTH;
        K.nw = NW;
        K.nu = NU;
        if (exact) {
            /* mostly high with sparse low cells: a bound that misses one
             * node is often too high */
            for (u = 0; u < NTH * NW; u++)
                V[u] = urand(0, 1) < 0.06 ? (double)(int)urand(0, 2)
                                           : 8.0 + (double)(int)urand(0, 3);
            /* wide enough a box that successors span up to the whole
             * axis: every width of the band lookups is reached */
            K.thmin = -8.0;
            K.thmax = 8.0;
            K.wmin = -16.0;
            K.wmax = 16.0;
            K.ihth = 0.5;
            K.ihw = 1.0;
            K.dt = 0.0625 * (double)(1 << (int)urand(0, 4));
            hu = 0.25;
        } else {
            if (edges == 2) {
                /* +-A a node in a checkerboard (a cell's D = +-4A), on a
                 * slope, a few nodes +inf */
                const double A = urand(0, 3), si = urand(-1, 1), sj = urand(-0.3, 0.3);
                V_A = A;
                for (u = 0; u < NTH * NW; u++)
                    V[u] = urand(0, 1) < 0.03 ? INFINITY
                                              : 6.0 + ((u / NW + u % NW) % 2 ? A : -A) +
                                                    si * (double)(u / NW) +
                                                    sj * (double)(u % NW) + urand(0, 0.01);
            } else {
                const int levels = 1 + (int)urand(0, 4);
                for (u = 0; u < NTH * NW; u++)
                    V[u] = urand(0, 1) < 0.1 ? INFINITY
                           : urand(0, 1) < 0.06
                               ? urand(0, 0.5)
                               : 2.0 + (double)(int)urand(0, levels) + urand(0, 0.01);
            }
            K.wmin = -2.0;
            K.wmax = 2.0;
            K.ihth = 1.0 / ((K.thmax - K.thmin) / (NTH - 1));
            K.ihw = 1.0 / ((K.wmax - K.wmin) / (NW - 1));
            /* saddles: long steps, so that the blends curve enough */
            K.dt = edges == 2 ? exp(urand(log(0.02), log(0.3))) : exp(urand(log(0.001), log(0.2)));
            hu = 20.0 / (NU - 1);
        }
        K.half_dt2 = 0.5 * K.dt * K.dt;
        K.idt = 1.0 / K.dt;
        K.ihalf_dt2 = 1.0 / K.half_dt2;
        for (u = 0; u < NU; u++)
            tau[u] = -10.0 + (double)u * hu;
        K.tau = tau;
        K.ihu = 1.0 / hu;
        K.hu = hu;
        /* bands of the lookup's own rows or taller (dp.c adds rows for
         * the successors' theta' span) */
        K.brows = KERN_BAND_ROWS(K.interp) + (int32_t)urand(0, 4);
        if (round % 8 == 7) {
            /* a block of rows all +inf: bounds that read only +inf */
            const int32_t a = (int32_t)urand(0, NTH), b = a + (int32_t)urand(0, NTH - a);
            for (u = a * NW; u < b * NW && u < NTH * NW; u++)
                V[u] = INFINITY;
        }
        band_min(V, NTH, NW, K.brows, KERN_BAND_COLS, B);
        band_min(V, NTH, NW, K.brows, KERN_BAND_NARROW, Bn);
        /* the cells' minima (the bilinear run search's), by definition;
         * dp.c leaves the last row and column unwritten: +inf there, so
         * that a read of them is caught */
        band_min(V, NTH, NW, 2, 2, CC);
        row_min_levels(V, NTH, NW, RM);
        for (u = 0; u < NTH * NW; u++)
            if (u / NW == NTH - 1 || u % NW == NW - 1)
                CC[u] = INFINITY;
        K.Vmin = INFINITY;
        for (u = 0; u < NTH * NW; u++)
            K.Vmin = V[u] < K.Vmin ? V[u] : K.Vmin;
        n = 1 + (int32_t)urand(0, NMAX);
        if (exact) {
            R.th = 0.25 * (double)(int)urand(-24, 25);
            R.inv_a1 = (urand(0, 1) < 0.5 ? 1.0 : -1.0) * (urand(0, 1) < 0.5 ? 1.0 : 2.0);
            R.q2 = round % 3 == 2 || (edges && round % 2) ? 1e-40
                   : urand(0, 1) < 0.5                    ? 16.0
                                                          : 32.0;
        } else {
            R.th = urand(-1.0, 1.0);
            R.inv_a1 = 1.0 / (urand(0, 1) < 0.5 ? urand(0.05, 1) : -urand(0.05, 1));
            R.q2 = urand(0.01, 2);
            if (edges == 2) {
                /* rows the run search takes (successors cross a node
                 * every few controls), P's curvature from far below the
                 * blends' to far above */
                R.inv_a1 = (urand(0, 1) < 0.5 ? 1.0 : -1.0) * urand(0.2, 1.0) * 0.05 / K.dt;
                R.q2 = exp(urand(log(1e-3), log(10.0)));
                if (round % 3)
                    /* the blends' curvature +-16 D dt^2 / q2 of P's, |D| =
                     * 4 A: from a third to three times */
                    R.q2 = 64.0 * (V_A + 0.05) * K.dt * K.dt / urand(0.33, 3.0);
            }
        }
        R.inv_A1 = 1.0 / (hu * R.inv_a1);
        for (t = 0; t < n; t++) {
            if (exact) {
                w[t] = (double)(int)urand(-14, 15);
                a0[t] = -10.0 + 0.25 * (double)(int)urand(0, NU);
                q0[t] = R.q2 < 1.0 ? (double)(int)urand(0, 3) : 0.0;
                q1[t] = 0.0;
                lo[t] = (int32_t)urand(0, 20);
                hi[t] = NU - 1 - (int32_t)urand(0, 20);
            } else {
                w[t] = urand(-2.0, 2.0);
                a0[t] = urand(-3, 3);
                q0[t] = urand(0, 5);
                q1[t] = urand(0, 1) < 0.3 ? 0.0 : urand(-2, 2);
                lo[t] = (int32_t)urand(0, NU);
                hi[t] = lo[t] + (int32_t)urand(0, NU - lo[t]);
                if (hi[t] > NU - 1)
                    hi[t] = NU - 1;
            }
        }
        if (exact && (edges || round % 4 == 2)) {
            /* a few ulps off the binary grid: positions a rounding away from
             * the half-integers where the nearest node changes, so that the
             * lanes' roundings and the run search's may disagree there */
            R.th = ulps(R.th);
            for (t = 0; t < n; t++) {
                w[t] = ulps(w[t]);
                a0[t] = ulps(a0[t]);
            }
        }
        for (t = 0; t < n; t++) {
            /* kern_rows' contract (dp.c node_interval): [lo, hi] holds every
             * control whose successor is in the box */
            hold_inbox(&K, R.th, R.inv_a1, w[t], a0[t], &lo[t], &hi[t]);
        }
        R.w = w;
        R.a0 = a0;
        R.q0 = q0;
        R.q1 = q1;
        R.lo = lo;
        R.hi = hi;
        /* half the rounds pass a kind per node: only kind 1 is scanned */
        for (t = 0; t < n; t++)
            kind[t] = urand(0, 1) < 0.25 ? (urand(0, 1) < 0.5 ? 0 : 2) : 1;
        R.kind = round % 4 < 2 ? kind : NULL;
        R.n = n;
        R.work = work;
        for (isa = 0; isa < 2; isa++) {
            if (isa == 1 && lanes8() < 0)
                break;
            K.isa = isa ? lanes8() : KERN_ISA_PORTABLE;
            /* band 0: no bound; 1: the band bound; 2: the run search over
             * the band bound's survivors (the band bound alone in rows it
             * does not take); 3: the run search alone (V's minimum bounds
             * the rows it does not take); 4: the same with the row minima
             * (RM) in its first cut */
            for (band = 0; band < 5; band++) {
                K.B = band == 1 || band == 2 ? B : NULL;
                K.Bn = K.B ? Bn : NULL;
                K.runs = band >= 2;
                /* the run search alone: the rows it does not take are
                 * bounded by V's minimum (dp.c's kern_grid.vlow) */
                K.vlow = band >= 3;
                K.RM = band == 4 ? RM : NULL;
                K.C = band >= 2 && K.interp == JDT_INTERP_BILINEAR ? CC : NULL;
                for (t = 0; t < n; t++) {
                    best[t] = -7.0;
                    arg[t] = -7;
                }
                {
                    /* the row's least cost (R->vmin, both ISAs): its
                     * nodes' least where every node is scanned, NaN
                     * where some are marked not to be */
                    double vm0 = -7.0, vr0 = INFINITY;
                    R.vmin = &vm0;
                    kern_rows_scan(&K, V, &R, best, arg, out);
                    R.vmin = NULL;
                    for (t = 0; t < n; t++)
                        vr0 = best[t] < vr0 ? best[t] : vr0;
                    if (R.kind)
                        ck_assert_msg(isnan(vm0), "round %d band %d: vmin %g with kinds", round,
                                      band, vm0);
                    else
                        ck_assert_msg(vm0 == vr0 || (isinf(vm0) && isinf(vr0)),
                                      "round %d band %d isa %d: the row's least %.17g, of its "
                                      "nodes %.17g",
                                      round, band, isa, vm0, vr0);
                }
                if (isa == 0 && band >= 1) {
                    /* the run search in scalar C (runs.c), node by node
                     * over the same intervals, with V's minimum as the
                     * first cut's bound (bands 1 to 3; with the band
                     * tables in 1 and 2, as dp.c runs it) or none (band
                     * 4), and the row through kern_runs_rows, dp.c's entry
                     * point: the rule's result wherever it takes the node;
                     * odd rounds round downwards (rule and search alike),
                     * which the search's own roundings must not depend on */
                    static double pw[NMAX * KERN_RUNS_PREP / sizeof(double)];
                    kern_runs_row rr;
                    const double *C0 = K.C;
                    const double vl = band == 4 ? -INFINITY : K.Vmin;
                    double rb[NMAX];
                    int32_t ra[NMAX];
                    const int down = round & 1;
                    /* bilinear: the cells' minima bound the runs */
                    K.C = K.interp == JDT_INTERP_BILINEAR ? CC : NULL;
                    if (down)
                        fesetround(FE_DOWNWARD);
                    kern_runs_row_init(&K, R.inv_a1, R.q2, &rr);
                    if (rr.ok) {
                        for (t = 0; t < n; t++)
                            ra[t] = -7;
                        kern_runs_rows(&K, V, &rr, &R, vl, rb, ra, pw);
                    }
                    if (rr.ok) {
                        /* and the row over every control, as dp.c passes
                         * it (lo, hi and kind NULL): the search takes the
                         * in-box controls from the nodes' own positions */
                        kern_rows R3 = R;
                        double rb3[NMAX];
                        int32_t ra3[NMAX];
                        R3.lo = R3.hi = R3.kind = NULL;
                        kern_runs_rows(&K, V, &rr, &R3, vl, rb3, ra3, pw);
                        for (t = 0; t < n; t++) {
                            const kern_node nd = rows_node(&R, t);
                            double bb;
                            /* the rule over every control, as the
                             * reference loop takes them */
                            const int32_t b = oracle(&K, V, &nd, 0, NU - 1, &bb);
                            if (ra3[t] == -2) {
                                sruns_left++;
                                continue;
                            }
                            if (!(ra3[t] == b && memcmp(&rb3[t], &bb, sizeof bb) == 0)) {
                                fesetround(FE_TONEAREST);
                                ck_abort_msg("round %d band %d node %d of %d, scalar run "
                                             "search's row over every control: index %d cost "
                                             "%.17g, rule %d %.17g",
                                             round, band, t, n, ra3[t], rb3[t], b, bb);
                            }
                            sruns_all++;
                        }
                    }
                    for (t = 0; t < n && rr.ok; t++) {
                        const kern_node nd = rows_node(&R, t);
                        double bs = -7.0, bb;
                        int32_t as = -7, b;
                        if (R.kind && kind[t] != 1)
                            continue;
                        b = oracle(&K, V, &nd, lo[t], hi[t], &bb);
                        if (ra[t] != -2 && !(ra[t] == b && memcmp(&rb[t], &bb, sizeof bb) == 0)) {
                            fesetround(FE_TONEAREST);
                            ck_abort_msg("round %d band %d node %d of %d, scalar run search's "
                                         "row: index %d cost %.17g, rule %d %.17g",
                                         round, band, t, n, ra[t], rb[t], b, bb);
                        }
                        if (!kern_runs_node(&K, V, &rr, &nd, lo[t], hi[t], vl, &bs, &as)) {
                            sruns_left++;
                            continue;
                        }
                        if (!(as == b && memcmp(&bs, &bb, sizeof bb) == 0)) {
                            fesetround(FE_TONEAREST);
                            ck_abort_msg("round %d band %d node %d of %d, scalar run search: "
                                         "index %d cost %.17g, rule %d %.17g%s",
                                         round, band, t, n, as, bs, b, bb,
                                         down ? " (rounding downwards)" : "");
                        }
                        sruns++;
                        if (edges == 1 && band == 3)
                            sruns_edge += edge_controls(&K, &nd, lo[t], hi[t]);
                    }
                    if (down)
                        fesetround(FE_TONEAREST);
                    K.C = C0;
                }
                if (isa == 1) {
                    /* the same row with the AVX-512 kernel's own
                     * intervals (R->lo NULL, every node scanned, as dp.c
                     * passes it): the same result for every node */
                    kern_rows R2 = R;
                    double best2[NMAX], work2[3 * (NMAX + 7)];
                    int32_t arg2[NMAX];
                    R2.lo = R2.hi = R2.kind = NULL;
                    R2.work = work2;
                    double bb, vm = -7.0, vr = INFINITY;
                    int32_t b;
                    /* and the row's least cost (R->vmin), as kern_min */
                    R2.vmin = &vm;
                    kern_rows_scan(&K, V, &R2, best2, arg2, out);
                    t = row_disagrees(&K, V, &R, lo, hi, best2, arg2, &b, &bb);
                    if (t >= 0)
                        ck_abort_msg("round %d band %d node %d of %d, own intervals: "
                                     "index %d cost %.17g, rule %d %.17g",
                                     round, band, t, n, arg2[t], best2[t], b, bb);
                    for (t = 0; t < n; t++)
                        vr = best2[t] < vr ? best2[t] : vr;
                    ck_assert_msg(vm == vr || (isinf(vm) && isinf(vr)),
                                  "round %d band %d: the row's least %.17g, of its nodes %.17g",
                                  round, band, vm, vr);
                    own += n;
                }
                if (isa == 1 && band == 2) {
                    /* rows the run search takes */
                    const double bw = K.dt * hu * R.inv_a1 * K.ihw;
                    const double bt = K.half_dt2 * hu * R.inv_a1 * K.ihth;
                    runs_rows += kern_runs_take(fabs(bw) + fabs(bt), NU);
                    near_rows++;
                }
                for (t = 0; t < n; t++) {
                    kern_node nd;
                    double bb;
                    int32_t b;
                    /* the AVX-512 kernel leaves each node's surviving
                     * controls [l2, h2] in work, and a cost U that every
                     * control outside them exceeds (white-box) */
                    const double l2 = work[t], h2 = work[((n + 7) & ~7) + t];
                    const double U = work[2 * ((n + 7) & ~7) + t];
                    if (R.kind && kind[t] != 1) {
                        if (!(best[t] == -7.0 && arg[t] == -7))
                            ck_abort_msg("round %d isa %d: node %d of kind %d written",
                                         round, K.isa, t, kind[t]);
                        continue;
                    }
                    nd = rows_node(&R, t);
                    b = oracle(&K, V, &nd, lo[t], hi[t], &bb);
                    if (!(arg[t] == b && memcmp(&best[t], &bb, sizeof bb) == 0))
                        ck_abort_msg("round %d isa %d band %d node %d of %d: index %d "
                                     "cost %.17g, rule %d %.17g",
                                     round, K.isa, band, t, n, arg[t], best[t], b, bb);
                    checked++;
                    if (edges == 1 && isa == 1 && band == 3)
                        edge += edge_controls(&K, &nd, lo[t], hi[t]);
                    if (edges == 2 && isa == 1 && band == 3 && b > lo[t] && b < hi[t])
                        curved += saddle_minimum(&K, V, &nd, b, hu);
                    if (isa == 1 && band >= 1) {
                        /* every control at the minimum cost survives */
                        double bu;
                        if (band == 1) {
                            inbox_w += hi[t] - lo[t] + 1;
                            surv_w += h2 >= l2 ? h2 - l2 + 1 : 0;
                        } else if (band == 2) {
                            inbox_r += hi[t] - lo[t] + 1;
                            surv_r += h2 >= l2 ? h2 - l2 + 1 : 0;
                        } else if (band == 3) {
                            inbox_a += hi[t] - lo[t] + 1;
                            surv_a += h2 >= l2 ? h2 - l2 + 1 : 0;
                        } else {
                            inbox_m += hi[t] - lo[t] + 1;
                            surv_m += h2 >= l2 ? h2 - l2 + 1 : 0;
                        }
                        /* every finite cost <= U (the minimum's among
                         * them) survives */
                        if (b >= 0)
                            for (u = lo[t]; u <= hi[t]; u++)
                                if (oracle(&K, V, &nd, u, u, &bu) >= 0 && bu <= U)
                                    if (!(l2 <= u && u <= h2))
                                        ck_abort_msg("round %d band %d node %d: control %d "
                                                     "of cost %.17g <= %.17g outside the "
                                                     "survivors [%g, %g] (minimum %.17g)",
                                                     round, band, t, u, bu, U, l2, h2, bb);
                        if (b >= 0 && !(bb <= U))
                            ck_abort_msg("round %d band %d node %d: the minimum %.17g "
                                         "above U = %.17g",
                                         round, band, t, bb, U);
                    }
                    if (isa == 1 && band == 1 && b >= 0) {
                        double bu;
                        for (u = b + 1; u <= hi[t]; u++)
                            if (oracle(&K, V, &nd, u, u, &bu) >= 0 && bu == bb) {
                                ties++;
                                break;
                            }
                        pruned++;
                    }
                }
            }
        }
    }
    fprintf(stderr, "kernel: %d row nodes checked, %d with the band bound on "
                    "%s, %d of them with a tied minimum; %.1f%% of the "
                    "intervals' controls survive the bound\n",
            checked, pruned, isa_name(lanes8()), ties, inbox_w ? 100.0 * (double)surv_w / (double)inbox_w : 0.0);
    ck_assert_int_gt(checked, nround * 3);
    fprintf(stderr, "kernel: the scalar run search takes %d row nodes over their intervals "
                    "and %d over every control (%d left to the caller)\n", sruns, sruns_all,
            sruns_left);
    ck_assert_int_gt(sruns, nround * 10);
    ck_assert_int_gt(sruns_all, nround * 10);
    if (edges == 1) {
        /* on every machine: the rows do put controls a rounding away
         * from a change of node or cell */
        fprintf(stderr, "kernel: %lld controls of the scalar search's rows a rounding away "
                        "from a change of node or cell\n", sruns_edge);
        ck_assert_int_gt(sruns_edge, nround);
    }
    if (lanes8() >= 0)
        ck_assert_int_gt(own, nround * 3);
    if (edges == 2) {
        fprintf(stderr, "kernel: %d minima inside a run whose blend weakens P's "
                        "curvature below half or turns it\n", curved);
        if (lanes8() >= 0)
            ck_assert_int_gt(curved, nround / 200);
        return;
    }
    if (edges) {
        fprintf(stderr, "kernel: %lld controls of these rows a rounding away from a "
                        "change of node or cell\n", edge);
        if (lanes8() >= 0)
            ck_assert_int_gt(edge, nround);
        return;
    }
    if (lanes8() >= 0) {
        fprintf(stderr, "kernel: the run search takes %d of %d rows; %.1f%% of the "
                        "intervals' controls survive it over the band bound, "
                        "%.1f%% alone, %.1f%% with the row minima\n",
                runs_rows, near_rows,
                inbox_r ? 100.0 * (double)surv_r / (double)inbox_r : 0.0,
                inbox_a ? 100.0 * (double)surv_a / (double)inbox_a : 0.0,
                inbox_m ? 100.0 * (double)surv_m / (double)inbox_m : 0.0);
        /* the row minima's cut is no wider than V's minimum's */
        if (!(surv_m <= surv_a && inbox_m == inbox_a))
            ck_abort_msg("run search with the row minima: %lld of %lld controls survive, "
                         "without %lld of %lld", surv_m, inbox_m, surv_a, inbox_a);
        ck_assert_int_gt(runs_rows, near_rows / 4);
        /* it prunes more than the band bound, over it and alone */
        if (!(surv_r * inbox_w < surv_w * inbox_r))
            ck_abort_msg("run search: %lld of %lld controls survive, band bound %lld "
                         "of %lld", surv_r, inbox_r, surv_w, inbox_w);
        if (!(surv_a * inbox_w < surv_w * inbox_a))
            ck_abort_msg("run search alone: %lld of %lld controls survive, band bound "
                         "%lld of %lld", surv_a, inbox_a, surv_w, inbox_w);
        ck_assert_int_gt(ties, nround / 6);
        /* the bound prunes */
        if (!(surv_w < inbox_w * 7 / 10))
            ck_abort_msg("%lld of %lld controls survive",
                         surv_w, inbox_w);
    } else {
        fprintf(stderr, "kernel: no eight-lane kernel here (AVX-512 or AVX2, CPU or build): the "
                        "lane-a-node kernel and its bound not run\n");
    }
}

START_TEST(rows_match_rule)
{
    rows_rounds(rounds(6000), 0);
}
END_TEST

/* The same on binary grids moved a few ulps (the nearest node or the cell
 * changes a rounding away from many controls), flat P half the time:
 * where the lanes' lookups and the run search's crossings may round
 * differently. */
START_TEST(runs_at_rounding_edges)
{
    rows_rounds(rounds(6000), 1);
}
END_TEST

/* The same on checkerboard V (bilinear): the cells' blends curve along
 * the runs against P or with it, so that the tight bound's least value
 * lies inside runs as well as at their ends. */
START_TEST(runs_tight_saddles)
{
    rows_rounds(rounds(4000), 2);
}
END_TEST

/* R as one node (R->n 1) with its intervals given ([*lo, *hi]) or the
 * row kernel's own (own set), and work its scratch. */
static void single_node(kern_rows *R, int own, int32_t *lo, int32_t *hi, double *work)
{
    R->lo = own ? NULL : lo;
    R->hi = own ? NULL : hi;
    R->kind = NULL;
    R->n = 1;
    R->work = work;
}

/* The cell minima (kern_grid.C) by definition: dp.c leaves the last row
 * and column unwritten, +inf here, so that a read of them is caught. */
static void cell_minima(const double *V, int32_t nth, int32_t nw, double *C)
{
    int32_t u;
    band_min(V, nth, nw, 2, 2, C);
    for (u = 0; u < nth * nw; u++)
        if (u / nw == nth - 1 || u % nw == nw - 1)
            C[u] = INFINITY;
}

/* The one node of R (R->n 1) by the eight-lane row kernel where the CPU
 * has it (avx) and by the scalar run search (runs.c, its first cut bounded
 * by vlow) where it takes the row: their indices and costs in arg[0],
 * best[0] and arg[1], best[1] (-7 where not run).  Returns whether the
 * scalar search ran. */
static int one_node_runs(const kern_grid *K, const double *V, const kern_rows *R, int32_t lo,
                         int32_t hi, double vlow, int avx, int32_t arg[2], double best[2])
{
    static double out[256];
    const kern_node nd = rows_node(R, 0);
    kern_runs_row rr;
    ck_assert_int_le(K->nu, 256);
    best[0] = best[1] = -7.0;
    arg[0] = arg[1] = -7;
    if (avx)
        kern_rows_scan(K, V, R, &best[0], &arg[0], out);
    kern_runs_row_init(K, R->inv_a1, R->q2, &rr);
    if (!rr.ok)
        return 0;
    ck_assert(kern_runs_node(K, V, &rr, &nd, lo, hi, vlow, &best[1], &arg[1]));
    return 1;
}

/* Two crossings at one control: on a binary grid, control 40's successor
 * lies exactly on a half-integer of both axes, and a few ulps off it the
 * lookup reads any of the four nodes around.  One of them at a time holds
 * the lowest V (P is flat), so where the lookup reads a corner that the
 * run search passes only in its short run between the two crossings (the
 * two orders' corners), control 40 is the unique minimum and the kernel
 * must keep it.  The corner lies at the grid's middle or next to one of
 * its edges (a node of the other order's corner may then be in the grid
 * where its mirror is not), the successors move either way along the
 * controls (1/a1 of either sign), and the nodes' intervals come from the
 * caller or, half the time, from the row kernel itself. */
START_TEST(runs_corner_nodes)
{
    enum { NTH = 9, NW = 33, NU = 81, U = 40 };
    static double V[NTH * NW], tau[NU];
    /* the corner's lower node (i0, j0): the middle, or next to an edge */
    static const int32_t ci0[] = { 4, 0, 7, 4, 4, 0, 7, 0, 7 };
    static const int32_t cj0[] = { 16, 16, 16, 0, 31, 0, 0, 31, 31 };
    int trial, corners = 0, edge_corners = 0, checked = 0, scalar = 0, own = 0;
    /* the AVX-512 row kernel where this CPU has it; the scalar run search
     * (runs.c) everywhere */
    const int avx = lanes8() >= 0;
    if (!avx)
        fprintf(stderr, "kernel: no eight-lane kernel here: the corner test runs the scalar "
                        "run search alone\n");
    for (trial = 0; trial < rounds(40000); trial++) {
        kern_grid K;
        kern_rows R;
        kern_node nd;
        memset(&R, 0, sizeof R);
        /* odd rounds: the run search's scratch, walks before their rests */
        R.rwork = (trial & 1) ? test_rwork : NULL;
        /* every third trial the middle, else an edge or a corner of the grid */
        const int where = trial % 3 == 0 ? 0 : (int)urand(1, 9);
        const int32_t i0 = ci0[where], j0 = cj0[where];
        /* the successors' direction along the controls, and the side (of
         * control 40, in controls) of the node of V 4 below */
        const double sg = urand(0, 1) < 0.5 ? 1.0 : -1.0;
        double w, a0, q0 = 0.0, q1, best[2], work[3 * 8], bb, x, y, av;
        int32_t lo = NU, hi = -1, arg[2], u, ci, cj, b, low, side, uv;
        memset(&K, 0, sizeof K);
        K.interp = JDT_INTERP_NEAREST;
        set_box(&K, -8.0, 8.0, 0.5, -16.0, 16.0, 1.0);
        binary_runs_grid(&K, tau, NTH, NW, NU);
        /* alpha(40) = 0: positions (th + w/2 + 8)/2 = i0 + 1/2, w + 16 =
         * j0 + 1/2; moved by about the positions' ulps (up to 4e-15 and
         * 7e-15) or less, each axis its own way */
        w = (double)j0 - 15.5 + ldexp((double)(int)urand(-4, 5), -(int)urand(46, 54));
        R.th = (double)(2 * i0) - 7.0 - 0.5 * ((double)j0 - 15.5) +
               ldexp((double)(int)urand(-4, 5), -(int)urand(47, 54));
        a0 = ldexp((double)(int)urand(-4, 5), -(int)urand(45, 54));
        R.inv_a1 = sg;
        R.inv_A1 = 4.0 * sg;
        R.q2 = 1e-40;
        /* the node of V 4 is read by controls 24 to 31 from control 40 on
         * the side where they stay in the box (either, in the middle) */
        side = urand(0, 1) < 0.5 ? 1 : -1;
        if (j0 == 0)
            side = (int)sg;
        else if (j0 == NW - 2)
            side = -(int)sg;
        else if (i0 == 0)
            side = (int)sg;
        else if (i0 == NTH - 2)
            side = -(int)sg;
        /* P all but flat (V decides), its vertex 20 controls to the
         * other side of control 40, or 38 to the same side (beyond the
         * node of V 4), in the box or not: the first cost, at the vertex
         * clamped into the box, must not find the corner node by itself */
        uv = urand(0, 1) < 0.5 ? U - 20 * side : U + 38 * side;
        av = (tau[uv] - 0.0) * R.inv_a1;
        q1 = -2.0 * R.q2 * av;
        R.w = &w;
        R.a0 = &a0;
        R.q0 = &q0;
        R.q1 = &q1;
        hold_inbox(&K, R.th, R.inv_a1, w, a0, &lo, &hi);
        ck_assert_int_le(lo, U);
        ck_assert_int_ge(hi, U);
        /* half the trials: the row kernel's own intervals (dp.c's way) */
        const int self = avx && (trial & 2);
        R.lo = self ? NULL : &lo;
        R.hi = self ? NULL : &hi;
        R.kind = NULL;
        R.n = 1;
        R.work = work;
        /* the node control 40 reads, as the rule rounds */
        {
            const double alpha = (tau[U] - a0) * R.inv_a1;
            x = (R.th + w * K.dt + alpha * K.half_dt2 - K.thmin) * K.ihth;
            y = (w + alpha * K.dt - K.wmin) * K.ihw;
            ci = (int32_t)(x + 0.5);
            cj = (int32_t)(y + 0.5);
        }
        /* one of the four nodes around the corner low, a node that
         * controls 64 to 71 (or 9 to 16) read halfway (a run search that
         * misses the low node finds this one and drops the others), the
         * rest high */
        low = (int)urand(0, 4);
        for (u = 0; u < NTH * NW; u++)
            V[u] = 8.0;
        V[(i0 + low / 2) * NW + j0 + low % 2] = 0.0;
        {
            const double alpha = (tau[U + 28 * side] - a0) * R.inv_a1;
            const double x4 = (R.th + w * K.dt + alpha * K.half_dt2 - K.thmin) * K.ihth;
            const double y4 = (w + alpha * K.dt - K.wmin) * K.ihw;
            ck_assert(x4 >= 0.0 && x4 <= NTH - 1 && y4 >= 0.0 && y4 <= NW - 1);
            V[(int32_t)(x4 + 0.5) * NW + (int32_t)(y4 + 0.5)] = 4.0;
        }
        nd = rows_node(&R, 0);
        b = oracle(&K, V, &nd, lo, hi, &bb);
        /* V's minimum, 0, bounds the scalar search's first cut */
        ck_assert(one_node_runs(&K, V, &R, lo, hi, 0.0, avx, arg, best));
        for (u = avx ? 0 : 1; u < 2; u++)
            if (!(arg[u] == b && memcmp(&best[u], &bb, sizeof bb) == 0))
                ck_abort_msg("trial %d, %s: corner (%d, %d), 1/a1 %g, %s intervals, th %a w %a "
                             "a0 %a, low node %d, control 40 reads (%d, %d): index %d cost "
                             "%.17g, rule %d %.17g",
                             trial, u ? "scalar run search" : "row kernel", i0, j0, sg,
                             self ? "own" : "given", R.th, w, a0, low, ci, cj, arg[u], best[u], b,
                             bb);
        checked += avx;
        own += self;
        scalar++;
        /* the lookup at the corner reads one axis's next node only */
        if ((ci == i0 + 1) != (cj == j0 + 1) && ci == i0 + low / 2 && cj == j0 + low % 2 &&
            b == U) {
            corners++;
            edge_corners += where != 0;
        }
    }
    fprintf(stderr, "kernel: %d corner rows (%d through the eight-lane kernel, %d of them "
                    "with its own intervals), %d with the unique minimum at a corner node the "
                    "run search meets only between two crossings, %d of them at an edge\n",
            scalar, checked, own, corners, edge_corners);
    ck_assert_int_gt(corners - edge_corners, 0);
    ck_assert_int_gt(edge_corners, 0);
    if (avx)
        ck_assert_int_gt(own, 0);
}
END_TEST

/* The bilinear tight bound's least value over a run's controls, at the
 * integer next to its quadratic's vertex on either side.  Along the
 * controls the cost is (u - uv)^2 (scaled) plus V's blend, linear in each
 * dtheta3 cell (V is the same along theta3), and the blend's slope falls
 * at the crossing after control Z: the least cost is at Z, the nearer
 * integer above the vertex of its run's quadratic (or, mirrored, at Z + 1,
 * the nearer below), and the next run's first (last) control costs less
 * than the other neighbour of that vertex.  A bound taken at the wrong
 * neighbour ranks the next run first, and its exact cost then drops the
 * run of the minimum. */
START_TEST(runs_tight_vertex_neighbours)
{
    enum { NTH = 9, NW = 33, NU = 81 };
    static double V[NTH * NW], CC[NTH * NW], tau[NU];
    int trial, checked = 0, scalar = 0, designed = 0, u;
    const int avx = lanes8() >= 0;
    for (trial = 0; trial < rounds(4000); trial++) {
        kern_grid K;
        kern_rows R;
        kern_node nd;
        memset(&R, 0, sizeof R);
        R.rwork = (trial & 1) ? test_rwork : NULL;
        memset(&K, 0, sizeof K);
        K.interp = JDT_INTERP_BILINEAR;
        set_box(&K, -8.0, 8.0, 0.5, -16.0, 16.0, 1.0);
        binary_runs_grid(&K, tau, NTH, NW, NU);
        /* the successors' direction; the mirror (minimum below or above the
         * crossing); the crossing of dtheta3 node k between controls Z and
         * Z + 1; V's level and scale (powers of two: exact sums) */
        const double sg = urand(0, 1) < 0.5 ? 1.0 : -1.0;
        const int flip = (int)urand(0, 2);
        const int32_t Z = (int32_t)urand(16, 57), k = (int32_t)urand(10, 23);
        const double G = (double)(int)urand(0, 100), lam = ldexp(1.0, (int)urand(-2, 3));
        /* the blend's slopes per control before and after the crossing,
         * and P's vertex, in controls */
        const double sb = flip ? 8.25 : -5.375, sa = flip ? 5.375 : -8.25;
        const int32_t uvc = flip ? Z + 4 : Z - 3;
        const int32_t umin = flip ? Z + 1 : Z;
        double w, a0 = 0.0, q0 = 0.0, q1, best[2], work[3 * 8], bb, av, vmin = INFINITY;
        int32_t lo = NU, hi = -1, arg[2], b, i, j;
        /* positions: dtheta3 w + 16 + sg (u - 40) / 8, k at control Z + 1/2 */
        w = (double)k - 16.0 - sg * ((double)Z + 0.5 - 40.0) / 8.0;
        R.th = 0.125 * (double)(int)urand(-16, 17);
        R.inv_a1 = sg;
        R.inv_A1 = 4.0 * sg;
        /* dt P over controls: lam (u - uvc)^2 + const */
        R.q2 = 32.0 * lam;
        av = (tau[uvc] - a0) * R.inv_a1;
        q1 = -2.0 * R.q2 * av;
        for (i = 0; i < NTH; i++)
            for (j = 0; j < NW; j++) {
                const double side = sg * (double)(j - k);
                V[i * NW + j] = side == 0.0 ? G : side < 0.0 ? G - 8.0 * sb * lam
                                                             : G + 8.0 * sa * lam;
                vmin = V[i * NW + j] < vmin ? V[i * NW + j] : vmin;
            }
        K.vlow = 1;
        K.Vmin = vmin;
        cell_minima(V, NTH, NW, CC);
        K.C = CC;
        R.w = &w;
        R.a0 = &a0;
        R.q0 = &q0;
        R.q1 = &q1;
        hold_inbox(&K, R.th, R.inv_a1, w, a0, &lo, &hi);
        ck_assert_int_le(lo, Z - 8);
        ck_assert_int_ge(hi, Z + 9);
        single_node(&R, trial & 2, &lo, &hi, work);
        nd = rows_node(&R, 0);
        b = oracle(&K, V, &nd, lo, hi, &bb);
        designed += b == umin;
        ck_assert(one_node_runs(&K, V, &R, lo, hi, vmin, avx, arg, best));
        for (u = avx ? 0 : 1; u < 2; u++)
            if (!(arg[u] == b && memcmp(&best[u], &bb, sizeof bb) == 0))
                ck_abort_msg("trial %d, %s: 1/a1 %g, %s, Z %d, k %d, G %g, scale %g, %s "
                             "intervals: index %d cost %.17g, rule %d %.17g",
                             trial, u ? "scalar run search" : "row kernel", sg,
                             flip ? "mirrored" : "not mirrored", Z, k, G, lam,
                             R.lo ? "given" : "own", arg[u], best[u], b, bb);
        checked += avx;
        scalar++;
    }
    fprintf(stderr, "kernel: %d rows of a blend that bends at a crossing (%d through the "
                    "eight-lane kernel), %d with the minimum where designed\n",
            scalar, checked, designed);
    /* the design holds (the rule's own minimum) in every row */
    ck_assert_int_eq(designed, scalar);
}
END_TEST

/* The band tables' second cut (bilinear) over the nodes a node's walk
 * reads, the cells' far side included.  The successors climb (or fall)
 * along one axis (theta3: a few rows, inside a box of four dtheta3 nodes;
 * or dtheta3: 6 to 24 columns, inside four theta3 rows), bands are 3 to 8
 * rows tall, and the one low node of V is the far corner of the last cell
 * the in-box controls read on that axis, so that a band one row short of
 * the rectangle, or a second window one column short, misses it and cuts
 * the controls that read it.  P's vertex lies at the other end of the
 * in-box controls. */
START_TEST(runs_band_far_side)
{
    enum { NU = 81, MAXN = 25 * 64 };
    static double V[MAXN], BB[2 * MAXN], CC[MAXN], tau[NU];
    static const double ihws[] = { 2.0, 3.0, 6.0, 8.0 };
    int trial, designed = 0, rows = 0, u, along[2] = { 0, 0 }, scalar = 0;
    const int avx = lanes8() >= 0;
    for (trial = 0; trial < rounds(8000); trial++) {
        kern_grid K;
        kern_rows R;
        kern_node nd;
        /* the axis the successors climb along: 0 theta3, 1 dtheta3 */
        const int ax = trial & 1;
        const double sg = urand(0, 1) < 0.5 ? 1.0 : -1.0, lam = ldexp(1.0, -(int)urand(1, 4));
        const double ihw = ax ? ihws[(int)urand(0, 4)] : 1.0;
        const int32_t nth = ax ? 4 : 25, nw = ax ? 64 : 4, nodes = nth * nw;
        double *const B = BB, *const Bn = BB + nodes;
        double w, a0 = 0.0, q0 = 0.0, q1, best[2], work[3 * 8], bb, av, ps = -1.0;
        int32_t lo = NU, hi = -1, arg[2], b, us = -1, uvc, is = 0, js = 0, band;
        memset(&R, 0, sizeof R);
        R.rwork = (trial & 2) ? test_rwork : NULL;
        memset(&K, 0, sizeof K);
        K.interp = JDT_INTERP_BILINEAR;
        /* theta3 rows 1/4 apart, positions 1/8 of a row a control; dtheta3
         * columns 1/ihw apart, ihw / 8 of a column a control */
        if (ax)
            set_box(&K, -0.375, 0.375, 4.0, 0.0, (double)(nw - 1) / ihw, ihw);
        else
            set_box(&K, -3.0, 3.0, 4.0, 0.0, 3.0, 1.0);
        binary_runs_grid(&K, tau, nth, nw, NU);
        K.brows = KERN_BAND_ROWS(K.interp) + (int32_t)urand(0, 6);
        if (ax) {
            /* theta' near the middle row, dtheta3 anywhere */
            w = (double)(int)urand(0, 8 * (nw - 1)) / (8.0 * ihw);
            R.th = 0.0625 * (double)(int)urand(-4, 5) - 0.5 * w;
        } else {
            w = 0.5 + 0.125 * (double)(int)urand(0, 17);
            R.th = (3.0 + 0.0625 * (double)(int)urand(0, 272)) / 4.0 - 3.0 - 0.5 * w;
        }
        R.inv_a1 = sg;
        R.inv_A1 = 4.0 * sg;
        hold_inbox(&K, R.th, R.inv_a1, w, a0, &lo, &hi);
        if (lo > hi)
            continue;
        /* the in-box control that reads the farthest cell on the axis,
         * with a weight on its far side; the low node there (the nearer
         * side of the other axis) */
        for (u = lo; u <= hi; u++) {
            const double alpha = (tau[u] - a0) * R.inv_a1;
            const double x = (R.th + w * K.dt + alpha * K.half_dt2 - K.thmin) * K.ihth;
            const double y = (w + alpha * K.dt - K.wmin) * K.ihw;
            int32_t i = (int32_t)x, j = (int32_t)y;
            double pa;
            i = i > nth - 2 ? nth - 2 : i;
            j = j > nw - 2 ? nw - 2 : j;
            pa = ax ? y : x;
            if ((ax ? y - (double)j : x - (double)i) > 0.0 && pa > ps) {
                ps = pa;
                us = u;
                is = ax ? (x - (double)i < 0.5 ? i : i + 1) : i + 1;
                js = ax ? j + 1 : (y - (double)j < 0.5 ? j : j + 1);
            }
        }
        if (us < 0 || us == (sg > 0 ? lo : hi))
            continue;
        for (u = 0; u < nodes; u++)
            V[u] = 8.0;
        V[is * nw + js] = -1000.0;
        K.Vmin = -1000.0;
        band_min(V, nth, nw, K.brows, KERN_BAND_COLS, B);
        band_min(V, nth, nw, K.brows, KERN_BAND_NARROW, Bn);
        cell_minima(V, nth, nw, CC);
        /* dt P = lam (u - uvc)^2 + const, its vertex at the other end */
        uvc = sg > 0 ? lo : hi;
        R.q2 = 32.0 * lam;
        av = (tau[uvc] - a0) * R.inv_a1;
        q1 = -2.0 * R.q2 * av;
        R.w = &w;
        R.a0 = &a0;
        R.q0 = &q0;
        R.q1 = &q1;
        R.kind = NULL;
        R.n = 1;
        R.work = work;
        nd = rows_node(&R, 0);
        b = oracle(&K, V, &nd, lo, hi, &bb);
        designed += b == us || (b >= 0 && fabs(tau[b] - tau[us]) <= 0.5);
        K.B = B;
        K.Bn = Bn;
        K.C = CC;
        /* the scalar search with the band tables; the row kernel with the
         * band bound alone (runs 0) and the run search over its survivors
         * (runs 1), with the caller's intervals and its own (band 2, 3) */
        for (band = 0; band < (avx ? 4 : 1); band++) {
            int32_t k, sc;
            K.runs = band & 1;
            R.lo = band < 2 ? &lo : NULL;
            R.hi = band < 2 ? &hi : NULL;
            sc = one_node_runs(&K, V, &R, lo, hi, K.Vmin, avx, arg, best);
            scalar += sc && band == 0;
            for (k = avx ? 0 : 1; k < 1 + sc; k++)
                if (!(arg[k] == b && memcmp(&best[k], &bb, sizeof bb) == 0))
                    ck_abort_msg("trial %d, %s, along %s (%d x %d nodes), band rows %d, runs "
                                 "%d: 1/a1 %g, theta3 %a w %a, low node (%d, %d) read by control "
                                 "%d: index %d cost %.17g, rule %d %.17g",
                                 trial, k ? "scalar run search" : "row kernel",
                                 ax ? "dtheta3" : "theta3", nth, nw, K.brows, K.runs, sg, R.th, w,
                                 is, js, us, arg[k], best[k], b, bb);
        }
        rows++;
        along[ax]++;
    }
    fprintf(stderr, "kernel: %d rows whose low node is the far corner of their last cell "
                    "(%d along theta3, %d along dtheta3; %d the scalar run search takes), %d "
                    "with the minimum next to it\n",
            rows, along[0], along[1], scalar, designed);
    ck_assert_int_gt(scalar, rows / 2);
    ck_assert_int_gt(along[0], rounds(8000) / 4);
    ck_assert_int_gt(along[1], rounds(8000) / 4);
    ck_assert_int_gt(designed, rows / 2);
}
END_TEST

/* A problem on the binary grid of dp.c's tests (dp_node_fast_on): dt
 * 1/2, theta3 in [-8, 8] (nth nodes), dtheta3 in [-16, 16] (nw), tau3 in
 * [-10, 10] (nu), the paper's robot and path otherwise. */
static void binary_problem(jdt_problem *p, int interp, int32_t nth, int32_t nw, int32_t nu)
{
    ck_assert_int_eq(jdt_problem_preset(p, "paper", NULL), JDT_OK);
    p->interp = interp;
    p->path.duration = 1.0;
    p->grid.stages = 3;
    p->grid.theta3.min = -8.0;
    p->grid.theta3.max = 8.0;
    p->grid.theta3.n = nth;
    p->grid.dtheta3.min = -16.0;
    p->grid.dtheta3.max = 16.0;
    p->grid.dtheta3.n = nw;
    p->grid.tau3.min = -10.0;
    p->grid.tau3.max = 10.0;
    p->grid.tau3.n = nu;
}

/* dp.c's node_fast (the portable path's block-min bound, for the rows the
 * scalar run search does not take, and JDT_KERNEL=blocks) against the
 * reference loop over every control (node_scan), node by node, on V
 * built to make the bound decide: P all but flat or gently curved, V
 * high but for sparse low nodes and blocks of +inf (binary-exact values,
 * so that ties are common), nodes whose successors leave the box, and
 * half the nodes a few ulps off the binary grid.  The block minima from
 * their definition. */
START_TEST(node_fast_matches_reference)
{
    enum { NTH = 33, NW = 33, NU = 81 };
    enum { NBTH = (NTH + DP_BLOCK - 1) / DP_BLOCK, NBW = (NW + DP_BLOCK - 1) / DP_BLOCK };
    static double V[NTH * NW], bmin[NBTH * NBW];
    int round, nodes = 0, finite = 0, moved = 0;
    for (round = 0; round < rounds(1500); round++) {
        jdt_problem p;
        double vmin = INFINITY;
        int32_t i, j, t;
        binary_problem(&p, round % 2 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST, NTH, NW, NU);
        for (i = 0; i < NTH * NW; i++)
            V[i] = urand(0, 1) < 0.06 ? (double)(int)urand(0, 3) : 8.0 + (double)(int)urand(0, 3);
        if (round % 4 == 3) {
            /* a block of rows all +inf */
            const int32_t a = (int32_t)urand(0, NTH), b = a + (int32_t)urand(0, NTH - a);
            for (i = a * NW; i < b * NW; i++)
                V[i] = INFINITY;
        }
        for (i = 0; i < NBTH * NBW; i++)
            bmin[i] = INFINITY;
        for (i = 0; i < NTH; i++)
            for (j = 0; j < NW; j++) {
                double *m = &bmin[(i / DP_BLOCK) * NBW + j / DP_BLOCK];
                *m = V[i * NW + j] < *m ? V[i * NW + j] : *m;
                vmin = V[i * NW + j] < vmin ? V[i * NW + j] : vmin;
            }
        for (t = 0; t < 32; t++) {
            kern_node nd;
            double bf, br;
            int32_t af, ar;
            memset(&nd, 0, sizeof nd);
            nd.th = 0.25 * (double)(int)urand(-36, 37);
            nd.w = (double)(int)urand(-18, 19) * 0.5;
            nd.a0 = -12.0 + 0.25 * (double)(int)urand(0, 97);
            /* 1/a1 up to 4: successors over up to 40 nodes each way, so
             * that some rectangles of blocks fall back on V's minimum */
            nd.inv_a1 = (urand(0, 1) < 0.5 ? 1.0 : -1.0) * ldexp(1.0, (int)urand(0, 3));
            nd.inv_A1 = 1.0 / (0.25 * nd.inv_a1);
            nd.q[2] = urand(0, 1) < 0.3 ? 1e-40 : urand(0, 1) < 0.5 ? 1.0 / 64.0 : 1.0 / 16.0;
            nd.q[1] = nd.q[2] * (double)(int)urand(-20, 21);
            nd.q[0] = (double)(int)urand(0, 3);
            if (t % 2) {
                nd.th = ulps(nd.th);
                nd.w = ulps(nd.w);
                nd.a0 = ulps(nd.a0);
                moved++;
            }
            ck_assert_int_eq(dp_node_fast_on(&p, V, bmin, vmin, NULL, &nd, 1, &br, &ar), JDT_OK);
            ck_assert_int_eq(dp_node_fast_on(&p, V, bmin, vmin, NULL, &nd, 0, &bf, &af), JDT_OK);
            if (!(af == ar && memcmp(&bf, &br, sizeof bf) == 0))
                ck_abort_msg("round %d node %d (%s): th %a w %a a0 %a 1/a1 %g q %a %a %a: "
                             "node_fast %d %.17g, reference %d %.17g",
                             round, t, p.interp ? "bilinear" : "nearest", nd.th, nd.w, nd.a0,
                             nd.inv_a1, nd.q[0], nd.q[1], nd.q[2], af, bf, ar, br);
            nodes++;
            finite += br < INFINITY;
        }
    }
    fprintf(stderr, "kernel: node_fast on %d nodes (%d a few ulps off the grid), %d with a "
                    "finite minimum\n",
            nodes, moved, finite);
    ck_assert_int_gt(finite, nodes / 4);
}
END_TEST

/* dp_row's last-but-one stage: the controls between the first and the
 * last whose successor's dtheta3 meets the terminal tolerance
 * (terminal_span, two bisections), against the reference loop over every
 * control, on a binary grid where successors land on +-tol exactly (the
 * tolerance's ends belong to the span), both signs and several sizes of
 * 1/a1, a few theta3 nodes infeasible at the last stage. */
START_TEST(terminal_span_matches_reference)
{
    enum { NTH = 33, NW = 33, NU = 81 };
    static unsigned char feas[NTH];
    static const double tols[] = { 0.0, 0.5, 1.0, 2.75 };
    int round, nodes = 0, finite = 0, edge = 0;
    for (round = 0; round < rounds(800); round++) {
        jdt_problem p;
        int32_t i, t;
        binary_problem(&p, round % 2 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST, NTH, NW, NU);
        /* 0: half a dtheta3 cell */
        p.terminal_tol = tols[round % 4];
        for (i = 0; i < NTH; i++)
            feas[i] = urand(0, 1) < 0.9;
        for (t = 0; t < 32; t++) {
            kern_node nd;
            double bf, br;
            int32_t af, ar;
            memset(&nd, 0, sizeof nd);
            nd.th = 0.25 * (double)(int)urand(-32, 33);
            nd.w = 0.5 * (double)(int)urand(-12, 13);
            nd.a0 = -12.0 + 0.25 * (double)(int)urand(0, 97);
            nd.inv_a1 = (urand(0, 1) < 0.5 ? 1.0 : -1.0) * ldexp(1.0, (int)urand(-1, 3));
            nd.inv_A1 = 1.0 / (0.25 * nd.inv_a1);
            nd.q[2] = urand(0, 1) < 0.5 ? 1.0 / 64.0 : 1.0;
            nd.q[1] = nd.q[2] * (double)(int)urand(-20, 21);
            nd.q[0] = (double)(int)urand(0, 3);
            ck_assert_int_eq(dp_node_fast_on(&p, NULL, NULL, 0.0, feas, &nd, 3, &br, &ar), JDT_OK);
            ck_assert_int_eq(dp_node_fast_on(&p, NULL, NULL, 0.0, feas, &nd, 2, &bf, &af), JDT_OK);
            if (!(af == ar && memcmp(&bf, &br, sizeof bf) == 0))
                ck_abort_msg("round %d node %d (%s, tol %g): th %a w %a a0 %a 1/a1 %g: terminal "
                             "span %d %.17g, reference %d %.17g",
                             round, t, p.interp ? "bilinear" : "nearest", p.terminal_tol, nd.th,
                             nd.w, nd.a0, nd.inv_a1, af, bf, ar, br);
            if (ar >= 0) {
                /* the minimum's successor on the tolerance's edge */
                const double alpha = (p.grid.tau3.min + (double)ar * 0.25 - nd.a0) * nd.inv_a1;
                const double w2 = nd.w + alpha * 0.5;
                const double tol = p.terminal_tol > 0.0 ? p.terminal_tol : 0.5;
                edge += fabs(w2) == tol;
                finite++;
            }
            nodes++;
        }
    }
    fprintf(stderr, "kernel: terminal span on %d nodes, %d with a finite minimum, %d of them "
                    "on the tolerance's edge\n",
            nodes, finite, edge);
    ck_assert_int_gt(finite, nodes / 4);
    ck_assert_int_gt(edge, 0);
}
END_TEST

/* Successors exactly on the box's top edges (theta3 = max, dtheta3 =
 * max, or both) at the control of P's vertex, whose cost every search
 * takes: the bilinear lookup there reads the cell n - 2 with weight 1 on
 * its far side and must not read past the grid.  V is allocated to its
 * size, so that the sanitizer legs see a read past it; its top rows and
 * columns hold the low values. */
START_TEST(top_edge_reads_in_grid)
{
    enum { NTH = 9, NW = 33, NU = 81 };
    static double CC[NTH * NW], tau[NU];
    double *const V = malloc(NTH * NW * sizeof *V);
    int trial, both = 0;
    const int avx = lanes8() >= 0;
    ck_assert_ptr_nonnull(V);
    for (trial = 0; trial < rounds(2000); trial++) {
        kern_grid K;
        kern_rows R;
        kern_node nd;
        const double sg = urand(0, 1) < 0.5 ? 1.0 : -1.0;
        const int32_t U = (int32_t)urand(20, 61), edge = (int32_t)urand(0, 3);
        double w, a0 = 0.0, q0 = 0.0, q1, best[2], work[3 * 8], bb, alpha, vmin = INFINITY;
        int32_t lo = NU, hi = -1, arg[2], b, k, sc;
        memset(&R, 0, sizeof R);
        R.rwork = (trial & 1) ? test_rwork : NULL;
        memset(&K, 0, sizeof K);
        K.interp = trial % 4 < 3 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST;
        set_box(&K, -8.0, 8.0, 0.5, -16.0, 16.0, 1.0);
        binary_runs_grid(&K, tau, NTH, NW, NU);
        /* control U's successor: dtheta3 w + alpha / 2, theta3 th + w / 2 +
         * alpha / 8, exactly; on the top edge of dtheta3 (edge 0, 2), of
         * theta3 (1, 2) */
        alpha = (tau[U] - a0) * sg;
        w = (edge != 1 ? 16.0 : 0.5 * (double)(int)urand(-20, 21)) - 0.5 * alpha;
        R.th = (edge != 0 ? 8.0 : 0.5 * (double)(int)urand(-12, 13)) - 0.5 * w - 0.125 * alpha;
        both += edge == 2;
        R.inv_a1 = sg;
        R.inv_A1 = 4.0 * sg;
        R.q2 = urand(0, 1) < 0.5 ? 1.0 / 16.0 : 1.0;
        q1 = -2.0 * R.q2 * alpha;
        for (k = 0; k < NTH * NW; k++) {
            const int top = k / NW >= NTH - 2 || k % NW >= NW - 2;
            V[k] = top ? (double)(int)urand(0, 3) : 8.0 + (double)(int)urand(0, 3);
            vmin = V[k] < vmin ? V[k] : vmin;
        }
        K.vlow = 1;
        K.Vmin = vmin;
        cell_minima(V, NTH, NW, CC);
        K.C = K.interp == JDT_INTERP_BILINEAR ? CC : NULL;
        R.w = &w;
        R.a0 = &a0;
        R.q0 = &q0;
        R.q1 = &q1;
        hold_inbox(&K, R.th, R.inv_a1, w, a0, &lo, &hi);
        ck_assert(lo <= U && U <= hi);
        single_node(&R, trial & 2, &lo, &hi, work);
        nd = rows_node(&R, 0);
        b = oracle(&K, V, &nd, lo, hi, &bb);
        sc = one_node_runs(&K, V, &R, lo, hi, vmin, avx, arg, best);
        for (k = avx ? 0 : 1; k < 1 + sc; k++)
            if (!(arg[k] == b && memcmp(&best[k], &bb, sizeof bb) == 0))
                ck_abort_msg("trial %d, %s (%s): edge %d, control %d, 1/a1 %g: index %d cost "
                             "%.17g, rule %d %.17g",
                             trial, k ? "scalar run search" : "row kernel",
                             K.interp ? "bilinear" : "nearest", edge, U, sg, arg[k], best[k], b,
                             bb);
        {
            /* the node-by-node kernel (the CPU's eight-lane one, or the
             * portable one) over every control of the interval, U's
             * among them */
            static double out[NU];
            double bs;
            const int32_t as = kern_scan(&K, V, &nd, lo, hi, out, &bs);
            if (!(as == b && memcmp(&bs, &bb, sizeof bb) == 0))
                ck_abort_msg("trial %d, node kernel (%s): edge %d, control %d, 1/a1 %g: index "
                             "%d cost %.17g, rule %d %.17g",
                             trial, K.interp ? "bilinear" : "nearest", edge, U, sg, as, bs, b,
                             bb);
        }
    }
    free(V);
    ck_assert_int_gt(both, 0);
}
END_TEST

/* The run search's first cut by the row minima (kern_grid.RM): rows of
 * nodes whose successors cross the top rows of the grid (or leave it),
 * with V's least values far away in the bottom rows, so that the rows'
 * minima cut far more than V's minimum; V there is high but for sparse
 * low nodes (binary-exact, so that ties are common).  A window of rows
 * read past the grid's last row, or a row of margin short, drops a low
 * node. */
START_TEST(runs_row_minima)
{
    enum { NTH = 40, NW = 33, NU = 81, NMAX = 19 };
    static double V[NTH * NW], CC[NTH * NW], RM[(KERN_RM_TOP + 1) * NTH], tau[NU], out[NU];
    int trial, checked = 0, top = 0;
    if (!have_lanes8("the row minima test"))
        return;
    for (trial = 0; trial < rounds(3000); trial++) {
        kern_grid K;
        kern_rows R;
        double w[NMAX], a0[NMAX], q0[NMAX], q1[NMAX], best[NMAX], work[3 * (NMAX + 7)];
        int32_t lo[NMAX], hi[NMAX], arg[NMAX], n, t, u, pass;
        memset(&R, 0, sizeof R);
        /* odd rounds: the run search's scratch, walks before their rests */
        R.rwork = (trial & 1) ? test_rwork : NULL;
        memset(&K, 0, sizeof K);
        K.interp = trial % 2 ? JDT_INTERP_BILINEAR : JDT_INTERP_NEAREST;
        set_box(&K, -8.0, -8.0 + 0.5 * (NTH - 1), 2.0, -16.0, 16.0, 1.0);
        binary_runs_grid(&K, tau, NTH, NW, NU);
        K.vlow = 1;
        for (u = 0; u < NTH * NW; u++)
            V[u] = u / NW < 4 ? -100.0
                   : urand(0, 1) < 0.08 ? (double)(int)urand(0, 3)
                                        : 8.0 + (double)(int)urand(0, 3);
        K.Vmin = -100.0;
        band_min(V, NTH, NW, 2, 2, CC);
        for (u = 0; u < NTH * NW; u++)
            if (u / NW == NTH - 1 || u % NW == NW - 1)
                CC[u] = INFINITY;
        K.C = K.interp == JDT_INTERP_BILINEAR ? CC : NULL;
        row_min_levels(V, NTH, NW, RM);
        n = 1 + (int32_t)urand(0, NMAX);
        /* the top rows: theta3 within 4 of the box's top */
        R.th = K.thmax - 0.25 * (double)(int)urand(0, 17);
        R.inv_a1 = urand(0, 1) < 0.5 ? 1.0 : -1.0;
        R.q2 = urand(0, 1) < 0.5 ? 1.0 / 64.0 : 1.0 / 16.0;
        R.inv_A1 = 1.0 / (K.hu * R.inv_a1);
        for (t = 0; t < n; t++) {
            w[t] = (double)(int)urand(-4, 5);
            a0[t] = -10.0 + 0.25 * (double)(int)urand(0, NU);
            q0[t] = (double)(int)urand(0, 3);
            q1[t] = 0.0;
            lo[t] = NU;
            hi[t] = -1;
            hold_inbox(&K, R.th, R.inv_a1, w[t], a0[t], &lo[t], &hi[t]);
            if (lo[t] > hi[t]) {
                lo[t] = 0;
                hi[t] = 0;
            }
        }
        R.w = w;
        R.a0 = a0;
        R.q0 = q0;
        R.q1 = q1;
        R.lo = lo;
        R.hi = hi;
        R.kind = NULL;
        R.n = n;
        R.work = work;
        /* pass 0: V's minimum alone; pass 1: the row minima */
        for (pass = 0; pass < 2; pass++) {
            K.RM = pass ? RM : NULL;
            kern_rows_scan(&K, V, &R, best, arg, out);
            {
                double bb;
                int32_t b;
                t = row_disagrees(&K, V, &R, lo, hi, best, arg, &b, &bb);
                if (t >= 0)
                    ck_abort_msg("trial %d pass %d node %d of %d (%s): index %d cost %.17g, "
                                 "rule %d %.17g",
                                 trial, pass, t, n, trial % 2 ? "bilinear" : "nearest",
                                 arg[t], best[t], b, bb);
            }
            checked += n;
            for (t = 0; t < n && pass; t++) {
                double bb;
                const kern_node nd = rows_node(&R, t);
                const int32_t b = oracle(&K, V, &nd, lo[t], hi[t], &bb);
                if (b >= 0) {
                    const double alpha = (tau[b] - a0[t]) * R.inv_a1;
                    const double th = R.th + w[t] * K.dt + alpha * K.half_dt2;
                    top += (th - K.thmin) * K.ihth > NTH - 4.0;
                }
            }
        }
    }
    fprintf(stderr, "kernel: row minima: %d nodes checked, %d minima in the last four rows\n",
            checked, top);
    ck_assert_int_gt(top, checked / 20);
}
END_TEST

/* dp.c's band tables (kern_band, row by row) equal the definition. */
START_TEST(band_rows_match_definition)
{
    enum { MAXN = 40 };
    static double V[MAXN * MAXN], B[MAXN * MAXN], Bn[MAXN * MAXN], row[MAXN],
        rown[MAXN], tmp[MAXN + KERN_BAND_COLS];
    int round;
    for (round = 0; round < rounds(2000); round++) {
        const int32_t nth = 1 + (int32_t)urand(0, MAXN - 1);
        const int32_t nw = 1 + (int32_t)urand(0, MAXN - 1);
        const int32_t rows = 1 + (int32_t)urand(0, 12);
        int32_t i, j;
        for (i = 0; i < nth * nw; i++)
            V[i] = urand(0, 1) < 0.2 ? INFINITY : urand(-5, 5);
        band_min(V, nth, nw, rows, KERN_BAND_COLS, B);
        band_min(V, nth, nw, rows, KERN_BAND_NARROW, Bn);
        for (i = 0; i < nth; i++) {
            kern_band(V, nth, nw, rows, i, row, rown, tmp);
            for (j = 0; j < nw; j++) {
                if (!(memcmp(&row[j], &B[i * nw + j], sizeof row[j]) == 0))
                    ck_abort_msg("round %d (%d x %d, %d rows) at (%d, %d): %.17g, "
                                 "definition %.17g",
                                 round, nth, nw, rows, i, j, row[j], B[i * nw + j]);
                if (!(memcmp(&rown[j], &Bn[i * nw + j], sizeof rown[j]) == 0))
                    ck_abort_msg("round %d (%d x %d, %d rows, narrow) at (%d, %d): %.17g, "
                                 "definition %.17g",
                                 round, nth, nw, rows, i, j, rown[j], Bn[i * nw + j]);
            }
        }
    }
}
END_TEST

/* dp.c's row minima's levels (kern_rm_build, from the rows' minima)
 * equal the definition wherever a window of 2^l rows fits. */
START_TEST(row_minima_match_definition)
{
    enum { MAXN = 80, MAXW = 7 };
    static double V[MAXN * MAXW], RM[(KERN_RM_TOP + 1) * MAXN], out[(KERN_RM_TOP + 1) * MAXN],
        rm[MAXN];
    int round, l;
    for (round = 0; round < rounds(2000); round++) {
        const int32_t nth = 1 + (int32_t)urand(0, MAXN - 1);
        const int32_t nw = 1 + (int32_t)urand(0, MAXW - 1);
        int32_t i, j;
        for (i = 0; i < nth * nw; i++)
            V[i] = urand(0, 1) < 0.2 ? INFINITY : urand(-5, 5);
        for (i = 0; i < nth; i++) {
            rm[i] = INFINITY;
            for (j = 0; j < nw; j++)
                rm[i] = V[i * nw + j] < rm[i] ? V[i * nw + j] : rm[i];
        }
        row_min_levels(V, nth, nw, RM);
        kern_rm_build(rm, nth, out);
        for (l = 0; l <= KERN_RM_TOP; l++)
            for (i = 0; i + (1 << l) <= nth; i++)
                if (memcmp(&out[l * nth + i], &RM[l * nth + i], sizeof out[0]) != 0)
                    ck_abort_msg("round %d (%d rows) level %d row %d: %.17g, definition %.17g",
                                 round, nth, l, i, out[l * nth + i], RM[l * nth + i]);
    }
}
END_TEST

/* kern_last_row: per node the first u of least P, as one running minimum
 * finds it, also where many controls tie at the minimum (steps under
 * tau3's ulp repeat its values; q2 = 0 makes P flat) and where P is never
 * < +inf; rows of 1 to 40 nodes, so that the vector loop and its tail
 * both run. */
START_TEST(last_row_first_of_ties)
{
    int round, tied = 0, none = 0, nodes = 0;
    const int nround = rounds(4000);
    for (round = 0; round < nround; round++) {
        const int32_t nu = 1 + (int32_t)urand(0, 120);
        const int32_t n = 1 + (int32_t)urand(0, 40);
        const double tmin = urand(-20, 20);
        const int kind = (int)urand(0, 4);
        double hu, ia1, q2, a0[40], q0[40], q1[40], best[40];
        int16_t got[40];
        int32_t u, j;
        /* sub-ulp steps (adjacent controls share a tau3), or normal */
        hu = kind == 0 ? fabs(tmin) * 0x1p-52 * urand(0.05, 3.0) : urand(0.001, 1.0);
        ia1 = urand(0, 1) < 0.5 ? urand(0.1, 10) : -urand(0.1, 10);
        q2 = kind == 1 ? 0.0 : urand(-1, 5);
        for (j = 0; j < n; j++) {
            a0[j] = urand(-10, 10);
            q0[j] = urand(-5, 5);
            q1[j] = kind == 1 && urand(0, 1) < 0.5 ? 0.0 : urand(-5, 5); /* P constant */
            if (kind == 2 && urand(0, 1) < 0.3)
                q0[j] = urand(0, 1) < 0.5 ? INFINITY : NAN;
        }
        kern_last_row(tmin, hu, nu, ia1, q2, n, a0, q0, q1, best, got);
        for (j = 0; j < n; j++) {
            double b = INFINITY;
            int32_t arg = -1, at = 0;
            for (u = 0; u < nu; u++) {
                const double tau3 = tmin + (double)u * hu;
                const double alpha = (tau3 - a0[j]) * ia1;
                const double P = q0[j] + alpha * (q1[j] + alpha * q2);
                if (P < b) {
                    b = P;
                    arg = u;
                }
            }
            for (u = 0; u < nu; u++) {
                const double alpha = (tmin + (double)u * hu - a0[j]) * ia1;
                at += q0[j] + alpha * (q1[j] + alpha * q2) == b;
            }
            tied += arg >= 0 && at > 1;
            none += arg < 0;
            nodes++;
            ck_assert_int_eq(got[j], arg);
            if (arg >= 0)
                ck_assert(best[j] == b);
        }
    }
    fprintf(stderr, "last_row: %d nodes in %d rows, %d with the minimum tied, %d with none\n",
            nodes, nround, tied, none);
    ck_assert_int_gt(tied, nodes / 8);
    ck_assert_int_gt(none, nodes / 100);
}
END_TEST

/* kern_intervals: every control whose successor the rule puts in the box
 * lies in [lo, hi] (kind 1), there is none when kind is 0, and rows or
 * nodes with non-finite terms or P not strictly convex get kind 2. */
START_TEST(intervals_hold_every_inbox_control)
{
    enum { NU = 61, NMAX = 23 };
    static double tau[NU], Vz[81], out[NU];
    int round, inside = 0, empty = 0, degenerate = 0, own = 0;
    const int nround = rounds(20000);
    for (round = 0; round < nround; round++) {
        kern_grid K;
        kern_rows R;
        double w[NMAX], a0[NMAX], q0[NMAX], q1[NMAX], hu;
        int32_t lo[NMAX], hi[NMAX], kind[NMAX], n, t, u;
        int bad_row;
        memset(&R, 0, sizeof R);
        memset(&K, 0, sizeof K);
        K.thmin = -1.0;
        K.thmax = 1.0;
        K.wmin = -2.0;
        K.wmax = 2.0;
        K.dt = exp(urand(log(0.001), log(0.3)));
        K.half_dt2 = 0.5 * K.dt * K.dt;
        K.idt = 1.0 / K.dt;
        K.ihalf_dt2 = 1.0 / K.half_dt2;
        K.nu = NU;
        hu = exp(urand(log(0.01), log(2.0)));
        for (u = 0; u < NU; u++)
            tau[u] = -30.0 * hu + (double)u * hu;
        K.tau = tau;
        n = 1 + (int32_t)urand(0, NMAX);
        R.th = urand(-1.2, 1.2);
        R.inv_a1 = 1.0 / (urand(0, 1) < 0.5 ? urand(0.05, 3) : -urand(0.05, 3));
        R.q2 = urand(0.01, 2);
        bad_row = urand(0, 1) < 0.05;
        if (bad_row)
            R.q2 = urand(0, 1) < 0.5 ? 0.0 : -1.0;
        R.inv_A1 = 1.0 / (hu * R.inv_a1);
        for (t = 0; t < n; t++) {
            w[t] = urand(-2.5, 2.5);
            a0[t] = urand(-40, 40) * hu;
            q0[t] = urand(0, 5);
            q1[t] = urand(0, 1) < 0.03 ? INFINITY : urand(-2, 2);
        }
        R.w = w;
        R.q0 = q0;
        R.q1 = q1;
        R.kind = NULL;
        R.n = n;
        kern_intervals(&K, &R, a0, n, lo, hi, kind);
        if (!bad_row && lanes8() >= 0) {
            /* the AVX-512 row kernel's own intervals (R->lo NULL, as dp.c
             * passes for rows kern_intervals calls row_ok), left in work
             * by a scan without a bound: kern_intervals' for kind 1, empty
             * for kind 0 (whose cost is +inf, control -1), every control
             * for kind 2 */
            double work[3 * (NMAX + 7)], best[NMAX];
            int32_t arg[NMAX];
            const int32_t off = (n + 7) & ~7;
            kern_grid K2 = K;
            kern_rows R2 = R;
            K2.isa = lanes8();
            K2.interp = JDT_INTERP_NEAREST;
            K2.nth = 9;
            K2.nw = 9;
            K2.ihth = 8.0 / (K.thmax - K.thmin);
            K2.ihw = 8.0 / (K.wmax - K.wmin);
            K2.hu = hu;
            K2.ihu = 1.0 / hu;
            R2.a0 = a0;
            R2.lo = R2.hi = R2.kind = NULL;
            R2.work = work;
            kern_rows_scan(&K2, Vz, &R2, best, arg, out);
            for (t = 0; t < n; t++) {
                const double l2 = work[t], h2 = work[off + t];
                const int okk = kind[t] == 1 ? l2 == lo[t] && h2 == hi[t]
                                : kind[t] == 0 ? h2 < l2 && arg[t] == -1 && best[t] == INFINITY
                                               : l2 == 0 && h2 == NU - 1;
                if (!okk)
                    ck_abort_msg("round %d node %d: the row kernel's own interval [%g, %g], "
                                 "kern_intervals' kind %d [%d, %d]",
                                 round, t, l2, h2, kind[t], lo[t], hi[t]);
                own++;
            }
        }
        for (t = 0; t < n; t++) {
            const int bad = bad_row || !isfinite(q1[t]);
            if (bad) {
                if (!(kind[t] == 2))
                    ck_abort_msg("round %d node %d: kind %d for a degenerate node",
                                 round, t, kind[t]);
                degenerate++;
                continue;
            }
            if (!(kind[t] == 0 || kind[t] == 1))
                ck_abort_msg("round %d node %d: kind %d",
                             round, t, kind[t]);
            if (kind[t] == 1)
                ck_assert(0 <= lo[t] && lo[t] <= hi[t] && hi[t] <= NU - 1);
            for (u = 0; u < NU; u++) {
                /* the rule's box test (oracle) */
                const double alpha = (tau[u] - a0[t]) * R.inv_a1;
                const double th = R.th + w[t] * K.dt + alpha * K.half_dt2;
                const double ww = w[t] + alpha * K.dt;
                if (th >= K.thmin && th <= K.thmax && ww >= K.wmin && ww <= K.wmax)
                    if (!(kind[t] == 1 && lo[t] <= u && u <= hi[t]))
                        ck_abort_msg("round %d node %d: in-box control %d outside "
                                     "kind %d [%d, %d]",
                                     round, t, u, kind[t], lo[t], hi[t]);
            }
            if (kind[t] == 1)
                inside++;
            else
                empty++;
        }
    }
    fprintf(stderr, "kernel: intervals of %d nodes, %d empty, %d degenerate; %d taken "
                    "by the row kernel itself\n",
            inside, empty, degenerate, own);
    if (lanes8() >= 0)
        ck_assert_int_gt(own, nround);
    ck_assert_int_gt(inside, nround / 2);
    ck_assert_int_gt(empty, nround / 20);
    ck_assert_int_gt(degenerate, nround / 20);
}
END_TEST

/* The solver's rows (task_row_eval_at without the angles, the path's
 * point and theta3's cosine and sine given) against task_row_eval (which
 * jdt_resolve and the trace use, and test-model checks against RNE): the
 * same bits in every field but the angles (the two share their code: this
 * checks that the angles and the cached inputs change nothing else);
 * their cosines and sines (from the IK without trig) within rounding of
 * the trig functions of task_row_eval's angles (independent of the
 * code); and kern_states bit for bit task_state_eval + criterion_quad
 * (both through task_quad), at random robots, times, theta3 and dtheta3,
 * in both criteria. */
START_TEST(rows_without_trig_match)
{
    jdt_problem p;
    int r, rows = 0, n = rounds(4000);
    double worst = 0.0;
    ck_assert_int_eq(jdt_problem_preset(&p, "paper", NULL), JDT_OK);
    for (r = 0; r < n; r++) {
        task_ctx c;
        task_at a;
        task_row A, B;
        const double t = urand(0.0, 1.2 * p.path.duration);
        const double th = urand(-3.5, 3.5);
        double w3[24], a0[24], q0[24], q1[24];
        int i, j, fa, fb, crit;
        p.robot.length[0] = urand(0.5, 1.5);
        p.robot.length[1] = urand(0.3, 1.2);
        p.robot.length[2] = urand(0.2, 0.8);
        p.robot.mass[0] = urand(2, 15);
        p.robot.mass[1] = urand(2, 12);
        p.robot.mass[2] = urand(1, 8);
        p.elbow = urand(0, 1) < 0.5 ? 1 : -1;
        task_ctx_init(&c, &p);
        memset(&A, 0, sizeof A);
        memset(&B, 0, sizeof B);
        task_at_eval(&c, t, &a);
        fa = task_row_eval_at(&c, &a, th, cos(th), sin(th), 0, &A);
        fb = task_row_eval(&c, t, th, &B);
        ck_assert_int_eq(fa, fb);
        ck_assert_int_eq(A.ik, B.ik);
        if (!B.ik)
            continue;
        rows++;
        ck_assert(isnan(A.theta[0]) && isnan(A.phi[0]));
        /* every field but the angles, bit for bit */
        memcpy(A.theta, B.theta, sizeof A.theta);
        memcpy(A.phi, B.phi, sizeof A.phi);
        ck_assert_msg(memcmp(&A, &B, sizeof A) == 0, "round %d: rows differ", r);
        for (i = 0; i < 3; i++) {
            const double e = fmax(fabs(B.cphi[i] - cos(B.phi[i])), fabs(B.sphi[i] - sin(B.phi[i])));
            worst = fmax(worst, e);
        }
        worst = fmax(worst, fmax(fabs(B.c2 - cos(B.theta[1])), fabs(B.s2 - sin(B.theta[1]))));
        worst = fmax(worst, fmax(fabs(B.c23 - cos(B.theta[1] + th)),
                                 fabs(B.s23 - sin(B.theta[1] + th))));
        for (j = 0; j < 24; j++)
            w3[j] = urand(-6.0, 6.0);
        for (crit = 0; crit < 2; crit++) {
            const int cr = crit ? JDT_CRITERION_P2 : JDT_CRITERION_P1;
            kern_states(&c, &B, cr, w3, 24, a0, q0, q1);
            for (j = 0; j < 24; j++) {
                task_state st;
                double q[3];
                task_state_eval(&c, &B, w3[j], &st);
                criterion_quad(cr, &B, &st, q);
                ck_assert(memcmp(&a0[j], &st.a0, sizeof(double)) == 0);
                ck_assert(memcmp(&q0[j], &q[0], sizeof(double)) == 0);
                ck_assert(memcmp(&q1[j], &q[1], sizeof(double)) == 0);
            }
        }
    }
    ck_assert_int_gt(rows, n / 4);
    ck_assert_msg(worst < 1e-14, "cosines and sines off by %g", worst);
}
END_TEST

/* crc32c (SSE4.2 where the CPU has it) equals the portable code on random
 * buffers, lengths and alignments, and gives the standard check value. */
START_TEST(crc32c_same_everywhere)
{
    static unsigned char buf[70000];
    int r;
    size_t i;
    ck_assert_uint_eq(crc32c(0, "123456789", 9), 0xE3069283u);
    ck_assert_uint_eq(crc32c_portable(0, "123456789", 9), 0xE3069283u);
    for (i = 0; i < sizeof buf; i++)
        buf[i] = (unsigned char)(urand(0, 256));
    for (r = 0; r < 3000; r++) {
        /* the last rounds: lengths about the three-way split (4096) */
        static const size_t edge[8] = {4095, 4096, 4097, 4103, 4104, 4119, 65536, 69000};
        const size_t off = (size_t)urand(0, 16);
        const size_t len = r >= 2992 ? edge[r - 2992] - (r == 2999 ? 16 : 0)
                                     : (size_t)urand(0, r < 2900 ? 64 : 69000);
        const uint32_t seed = (uint32_t)urand(0, 4294967295.0);
        ck_assert_uint_eq(crc32c(seed, buf + off, len),
                          crc32c_portable(seed, buf + off, len));
    }
}
END_TEST

int main(void)
{
    Suite *s;
    const int n = named_isa();
    if (n >= 0 && (!kern_isa_runs(n) || !kern_isa_runs(KERN_ISA_AVX512) || n == kern_isa())) {
        /* test-kernel-avx2, -avx512, -avx512sg: the builds beside the
         * best one on an AVX-512 CPU */
        if (!kern_isa_runs(KERN_ISA_AVX512))
            fprintf(stderr, "kernel: no AVX-512 on this CPU (or in this build): the plain "
                            "run takes its best kernel, %s\n",
                    isa_name(kern_isa()));
        else
            fprintf(stderr, "kernel: this CPU's best kernel is %s: the plain run covers it\n",
                    isa_name(kern_isa()));
        return 77;
    }
    s = suite_create("kernel");
    TCase *tc = tcase_create("scan");
    tcase_add_test(tc, scan_matches_rule);
    tcase_add_test(tc, prune_keeps_exact_ties);
    tcase_add_test(tc, window_rows_match_definition);
    tcase_add_test(tc, rows_match_rule);
    tcase_add_test(tc, runs_at_rounding_edges);
    tcase_add_test(tc, runs_tight_saddles);
    tcase_add_test(tc, runs_corner_nodes);
    tcase_add_test(tc, runs_tight_vertex_neighbours);
    tcase_add_test(tc, runs_band_far_side);
    tcase_add_test(tc, node_fast_matches_reference);
    tcase_add_test(tc, terminal_span_matches_reference);
    tcase_add_test(tc, top_edge_reads_in_grid);
    tcase_add_test(tc, runs_row_minima);
    tcase_add_test(tc, band_rows_match_definition);
    tcase_add_test(tc, row_minima_match_definition);
    tcase_add_test(tc, intervals_hold_every_inbox_control);
    tcase_add_test(tc, last_row_first_of_ties);
    tcase_add_test(tc, crc32c_same_everywhere);
    tcase_add_test(tc, rows_without_trig_match);
    suite_add_tcase(s, tc);
    return test_run(s);
}
