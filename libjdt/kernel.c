/*
 * kernel.c - the solver's inner loops, written for the vectoriser.
 *
 * Invariants:
 *  - Every value is the same C expression, in the same order, as the
 *    scalar reference (dp.c node_cost, task.c task_state_eval,
 *    internal.h lookup_cost); with FP contraction off, IEEE arithmetic gives
 *    the same bits in a vector lane as in a scalar register, so the
 *    reference and fast paths write byte-identical policies on any ISA.
 *  - The loops have no calls and no early exits: branches are selects, and
 *    out-of-box lanes are clamped into the grid before their (discarded)
 *    table read, so no lane converts an out-of-range double or reads out
 *    of bounds.
 *  - On x86-64 with GCC or Clang each kernel is compiled for AVX-512, AVX2
 *    and the baseline ISA, and the loader picks one for the running CPU
 *    (target_clones); elsewhere it is portable C.
 */
#include "internal.h"

#if defined(JDT_HAVE_TARGET_CLONES)
#define KERN_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define KERN_CLONES
#endif

KERN_CLONES
void kern_states(const task_ctx *c, const task_row *r, int criterion,
                 const double *restrict w3v, int32_t n, double *restrict a0v,
                 double *restrict q0v, double *restrict q1v)
{
    /* task_state_eval's tau0 (or tau_d0) as the row's quadratics in w3,
     * with task_quad's expression, then criterion_quad's */
    const int p1 = criterion == JDT_CRITERION_P1;
    const double(*g)[3] = p1 ? r->ptaud : r->ptau;
    const double a0c[3] = {r->ptau[2][0], r->ptau[2][1], r->ptau[2][2]};
    const double g0c[3] = {g[0][0], g[0][1], g[0][2]};
    const double g1c[3] = {g[1][0], g[1][1], g[1][2]};
    const double g2c[3] = {g[2][0], g[2][1], g[2][2]};
    const double e0 = p1 ? r->taud1[0] : r->tau1[0];
    const double e1 = p1 ? r->taud1[1] : r->tau1[1];
    const double e2 = p1 ? r->taud1[2] : r->tau1[2];
    int32_t j;
    (void)c;
    for (j = 0; j < n; j++) {
        const double w3 = w3v[j];
        const double g0 = task_quad(g0c, w3);
        const double g1 = task_quad(g1c, w3);
        const double g2 = task_quad(g2c, w3);
        a0v[j] = task_quad(a0c, w3);
        /* criterion_quad */
        q0v[j] = g0 * g0 + g1 * g1 + g2 * g2;
        q1v[j] = 2.0 * (g0 * e0 + g1 * e1 + g2 * e2);
    }
}

/* costs' loop, the lookup a constant (inlined twice); the grid's and the
 * node's values in locals, so that every read is unconditional and the
 * loop vectorises */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void costs_loop(const kern_grid *K, const double *restrict V,
                              const kern_node *nd, int32_t lo, int32_t hi,
                              double *restrict out, const int nearest)
{
    const kern_grid G = *K;
    const kern_node N = *nd;
    const double thw = N.th + N.w * G.dt, dt = G.dt;
    int32_t u;
    for (u = lo; u <= hi; u++) {
        double P, xc, yc, ux = 0.0, uy = 0.0, v;
        int32_t i, j;
        const int in = kern_successor(&G, &N, thw, u, &P, &xc, &yc);
        kern_lookup_index(&G, nearest, xc, yc, &ux, &uy, &i, &j);
        /* read unconditionally (the indices are clamped into the grid) */
        v = kern_lookup_value(&G, nearest, V, ux, uy, i, j);
        out[u] = in ? dt * P + v : INFINITY;
    }
}

KERN_CLONES
static void costs(const kern_grid *K, const double *restrict V,
                  const kern_node *nd, int32_t lo, int32_t hi,
                  double *restrict out)
{
    /* the lookup's branch outside the loop, which then vectorises */
    if (K->interp == JDT_INTERP_NEAREST)
        costs_loop(K, V, nd, lo, hi, out, 1);
    else
        costs_loop(K, V, nd, lo, hi, out, 0);
}

/* The first lowest of x[0..n): the minimum is exact in any order (no
 * NaN reaches here), so it is taken lane-wise, then the first index
 * holding it; -1 if every value is +inf. */
KERN_CLONES
static int32_t first_min(const double *restrict x, int32_t n, double *best)
{
    double m[8] = {INFINITY, INFINITY, INFINITY, INFINITY,
                   INFINITY, INFINITY, INFINITY, INFINITY};
    double b;
    int32_t u, l;
    for (u = 0; u + 8 <= n; u += 8)
        for (l = 0; l < 8; l++)
            m[l] = x[u + l] < m[l] ? x[u + l] : m[l];
    for (; u < n; u++)
        m[0] = x[u] < m[0] ? x[u] : m[0];
    b = m[0];
    for (l = 1; l < 8; l++)
        b = m[l] < b ? m[l] : b;
    *best = b;
    if (!(b < INFINITY))
        return -1;
    for (u = 0; u < n; u++)
        if (x[u] == b)
            return u;
    return -1; /* unreachable */
}

/* Row i of the window-minimum table: out[j] = min V over nodes
 * [i, i+win) x [j, j+win), for j in [0, nw - win]. */
KERN_CLONES
void kern_window(const double *restrict V, int32_t nw, int32_t win, int32_t i,
                 double *restrict out)
{
    int32_t a, j;
    for (j = 0; j <= nw - win; j++)
        out[j] = INFINITY;
    for (a = 0; a < win; a++) {
        const double *row = V + (size_t)(i + a) * (size_t)nw;
        for (j = 0; j <= nw - win; j++) {
            double m = out[j] < row[j] ? out[j] : row[j];
            m = m < row[j + 1] ? m : row[j + 1];
            if (win == 3)
                m = m < row[j + 2] ? m : row[j + 2];
            out[j] = m;
        }
    }
}

/* x is finite (x - x is NaN for +-inf and NaN): a select, not a call */
#define KERN_FINITE(x) ((x) - (x) == 0.0)

/* Branch-free (selects and bitwise ands), so that it vectorises; the
 * clamps come before the conversions, so every converted value is in
 * [0, nu - 1] (NaN goes to 0 and is flagged). */
KERN_CLONES
void kern_intervals(const kern_grid *K, const kern_rows *R, const double *restrict a0v,
                    int32_t n, int32_t *restrict lo, int32_t *restrict hi,
                    int32_t *restrict kind)
{
    const double wmin = K->wmin, wmax = K->wmax, thmin = K->thmin,
                 thmax = K->thmax, dt = K->dt, idt = K->idt,
                 ih2 = K->ihalf_dt2, umin = K->tau[0], th = R->th,
                 ia1 = R->inv_a1, iA1 = R->inv_A1, q2 = R->q2;
    const double *restrict wv = R->w, *restrict q0v = R->q0, *restrict q1v = R->q1;
    const double top = (double)(K->nu - 1);
    const int row_ok = kern_row_ok(R);
    int32_t t;
    for (t = 0; t < n; t++) {
        const double w = wv[t];
        double alo = (wmin - w) * idt, ahi = (wmax - w) * idt;
        const double b0 = (thmin - th - w * dt) * ih2;
        const double b1 = (thmax - th - w * dt) * ih2;
        double A0, u0, u1, m;
        int ok, any, e;
        alo = b0 > alo ? b0 : alo;
        ahi = b1 < ahi ? b1 : ahi;
        ok = row_ok & KERN_FINITE(alo) & KERN_FINITE(ahi) &
             KERN_FINITE(q0v[t] + q1v[t] + q2);
        /* empty up to rounding: the few controls at the edge */
        m = 0.5 * (alo + ahi);
        e = alo > ahi;
        alo = e ? m : alo;
        ahi = e ? m : ahi;
        A0 = (umin - a0v[t]) * ia1;
        u0 = (alo - A0) * iA1;
        u1 = (ahi - A0) * iA1;
        m = u0 < u1 ? u0 : u1;
        u1 = u0 < u1 ? u1 : u0;
        u0 = m;
        any = (u1 >= -2.0) & (u0 <= top + 2.0);
        /* floor and ceil by conversion, on values clamped to [-4, nu + 3]
         * (NaN to -4) */
        u0 = u0 >= -4.0 ? u0 : -4.0;
        u0 = u0 <= top + 4.0 ? u0 : top + 4.0;
        u1 = u1 >= -4.0 ? u1 : -4.0;
        u1 = u1 <= top + 4.0 ? u1 : top + 4.0;
        {
            const double f = (double)(int32_t)u0, c = (double)(int32_t)u1;
            u0 = (f > u0 ? f - 1.0 : f) - 2.0;
            u1 = (c < u1 ? c + 1.0 : c) + 2.0;
        }
        u0 = u0 >= 0.0 ? u0 : 0.0;
        u1 = u1 <= top ? u1 : top;
        any = any & (u0 <= u1);
        u0 = u0 <= top ? u0 : 0.0;
        u1 = u1 >= 0.0 ? u1 : 0.0;
        {
            const int32_t l = (int32_t)u0, h = (int32_t)u1;
            lo[t] = any ? l : 0;
            hi[t] = any ? h : -1;
        }
        kind[t] = ok ? any : 2;
    }
}

/* The least of v[0..n-1] (+inf if none is less), by eight running
 * minima (a vector with the eight-lane kernels). */
double kern_min(const kern_grid *K, const double *restrict v, int32_t n)
{
    double m[8] = {INFINITY, INFINITY, INFINITY, INFINITY,
                   INFINITY, INFINITY, INFINITY, INFINITY};
    double r = INFINITY;
    int32_t q, k;
    (void)K;
#if defined(JDT_HAVE_AVX512_KERNEL)
    if (K->isa == KERN_ISA_AVX512)
        return kern_min_avx512(v, n);
    if (K->isa == KERN_ISA_AVX512SG)
        return kern_min_avx512sg(v, n);
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
    if (K->isa == KERN_ISA_AVX2)
        return kern_min_avx2(v, n);
#endif
    for (q = 0; q + 8 <= n; q += 8)
        for (k = 0; k < 8; k++)
            m[k] = v[q + k] < m[k] ? v[q + k] : m[k];
    for (; q < n; q++)
        r = v[q] < r ? v[q] : r;
    for (k = 0; k < 8; k++)
        r = m[k] < r ? m[k] : r;
    return r;
}

void kern_rm_build(const double *restrict rm, int32_t nth, double *restrict out)
{
    int32_t l, i;
    for (i = 0; i < nth; i++)
        out[i] = rm[i];
    for (l = 1; l <= KERN_RM_TOP; l++) {
        const double *prev = out + (size_t)(l - 1) * (size_t)nth;
        double *cur = out + (size_t)l * (size_t)nth;
        const int32_t h = (int32_t)1 << (l - 1);
        for (i = 0; i + 2 * h <= nth; i++)
            cur[i] = prev[i] < prev[i + h] ? prev[i] : prev[i + h];
        for (; i < nth; i++)
            cur[i] = INFINITY; /* never read: no window of 2^l rows there */
    }
}

/* A lane a node, the controls in increasing order with a strict <: the
 * first u of least P per node, as the reference loop finds it; the
 * loop over the row's nodes vectorises. */
KERN_CLONES
void kern_last_row(double tmin, double hu, int32_t nu, double inv_a1, double q2,
                   int32_t n, const double *restrict a0v, const double *restrict q0v,
                   const double *restrict q1v, double *restrict best,
                   int16_t *restrict arg)
{
    int32_t u, j;
    for (j = 0; j < n; j++) {
        best[j] = INFINITY;
        arg[j] = -1;
    }
    for (u = 0; u < nu; u++) {
        const double tau3 = tmin + (double)u * hu;
        const int16_t uu = (int16_t)u;
        for (j = 0; j < n; j++) {
            const double alpha = control_alpha(tau3, a0v[j], inv_a1);
            const double P = q0v[j] + alpha * (q1v[j] + alpha * q2);
            const int lt = P < best[j];
            best[j] = lt ? P : best[j];
            arg[j] = lt ? uu : arg[j];
        }
    }
}

/* Row i of the band-minimum tables: the rows' column minima, then
 * windows of 2, 4, ... columns by doubling (+inf past the last column),
 * copied out at KERN_BAND_NARROW and KERN_BAND_COLS columns. */
KERN_CLONES
void kern_band(const double *restrict V, int32_t nth, int32_t nw,
               int32_t rows, int32_t i, double *restrict out,
               double *restrict outn, double *restrict tmp)
{
    int32_t a, j, w;
    for (j = 0; j < nw + KERN_BAND_COLS; j++)
        tmp[j] = INFINITY;
    for (a = i; a < i + rows && a < nth; a++) {
        const double *row = V + (size_t)a * (size_t)nw;
        for (j = 0; j < nw; j++)
            tmp[j] = row[j] < tmp[j] ? row[j] : tmp[j];
    }
    for (w = 1; w < KERN_BAND_COLS; w *= 2) {
        if (w == KERN_BAND_NARROW)
            for (j = 0; j < nw; j++)
                outn[j] = tmp[j];
        for (j = 0; j < nw; j++)
            tmp[j] = tmp[j + w] < tmp[j] ? tmp[j + w] : tmp[j];
    }
    for (j = 0; j < nw; j++)
        out[j] = tmp[j];
}

int kern_isa_runs(int isa)
{
    switch (isa) {
    case KERN_ISA_PORTABLE:
        return 1;
#if defined(JDT_HAVE_AVX512_KERNEL)
    case KERN_ISA_AVX512:
    case KERN_ISA_AVX512SG:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx2");
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
    case KERN_ISA_AVX2:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
    default:
        return 0;
    }
}

/* On AVX-512 the gathers as loads on AMD CPUs (kernel_avx512sg.c: on
 * one Zen 4, ./tools/bench --full's paper preset on two threads took
 * 8.77 s nearest and 17.02 s bilinear against 12.04 s and 20.87 s with
 * VGATHER, the README's Speed section), the instruction elsewhere
 * (session 10's machine's figures; the loads not measured there). */
int kern_isa(void)
{
    if (kern_isa_runs(KERN_ISA_AVX512)) {
#if defined(JDT_HAVE_AVX512_KERNEL)
        if (__builtin_cpu_is("amd"))
            return KERN_ISA_AVX512SG;
#endif
        return KERN_ISA_AVX512;
    }
    if (kern_isa_runs(KERN_ISA_AVX2))
        return KERN_ISA_AVX2;
    return KERN_ISA_PORTABLE;
}

int32_t kern_scan(const kern_grid *K, const double *V, const kern_node *nd,
                  int32_t lo, int32_t hi, double *out, double *best)
{
    int32_t u;
#if defined(JDT_HAVE_AVX512_KERNEL)
    if (K->isa == KERN_ISA_AVX512)
        return kern_scan_avx512(K, V, nd, lo, hi, best);
    if (K->isa == KERN_ISA_AVX512SG)
        return kern_scan_avx512sg(K, V, nd, lo, hi, best);
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
    if (K->isa == KERN_ISA_AVX2)
        return kern_scan_avx2(K, V, nd, lo, hi, best);
#endif
    costs(K, V, nd, lo, hi, out);
    u = first_min(out + lo, hi - lo + 1, best);
    return u < 0 ? -1 : lo + u;
}

void kern_scan_batch(const kern_grid *K, const double *V, const kern_node *nd,
                     const int32_t *lo, const int32_t *hi, int32_t n,
                     double *best, int32_t *arg, double *out, double *work,
                     uint32_t *mask)
{
    int32_t t;
#if defined(JDT_HAVE_AVX512_KERNEL)
    if (K->isa == KERN_ISA_AVX512) {
        kern_scan_batch_avx512(K, V, nd, lo, hi, n, best, arg, work, mask);
        return;
    }
    if (K->isa == KERN_ISA_AVX512SG) {
        kern_scan_batch_avx512sg(K, V, nd, lo, hi, n, best, arg, work, mask);
        return;
    }
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
    if (K->isa == KERN_ISA_AVX2) {
        kern_scan_batch_avx2(K, V, nd, lo, hi, n, best, arg, work, mask);
        return;
    }
#endif
    (void)work;
    (void)mask;
    for (t = 0; t < n; t++)
        arg[t] = kern_scan(K, V, &nd[t], lo[t], hi[t], out, &best[t]);
}

void kern_rows_scan(const kern_grid *K, const double *V, const kern_rows *R,
                    double *best, int32_t *arg, double *out)
{
    kern_node nd;
    int32_t t;
#if defined(JDT_HAVE_AVX512_KERNEL)
    if (K->isa == KERN_ISA_AVX512) {
        kern_rows_avx512(K, V, R, best, arg);
        return;
    }
    if (K->isa == KERN_ISA_AVX512SG) {
        kern_rows_avx512sg(K, V, R, best, arg);
        return;
    }
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
    if (K->isa == KERN_ISA_AVX2) {
        kern_rows_avx2(K, V, R, best, arg);
        return;
    }
#endif
    for (t = 0; t < R->n; t++) {
        if (R->kind && R->kind[t] != 1)
            continue;
        kern_rows_node(R, t, &nd);
        arg[t] = kern_scan(K, V, &nd, R->lo[t], R->hi[t], out, &best[t]);
    }
    if (R->vmin)
        *R->vmin = R->kind ? NAN : kern_min(K, best, R->n);
}
