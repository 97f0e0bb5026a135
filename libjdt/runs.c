/*
 * runs.c - the run search in scalar C: the fast path's default wherever
 * the AVX-512 row kernel is not (other x86-64 CPUs, aarch64, any C99
 * compiler).  One node at a time.
 *
 * Along a node's controls x the successor's positions (in nodes) are
 * affine, pos_w(x) = Aw + bw x and pos_t(x) = At + bt x in real
 * arithmetic, so the node that the lookup reads (nearest) or the cell
 * whose corners it blends (bilinear) changes only where a position
 * crosses a half-integer (an integer): the controls fall into runs that
 * read one node or one cell.  Over a run dt P is a convex quadratic,
 * dv + dc (x - uv)^2, and V_{k+1} is one value (nearest) or at least the
 * cell's minimum (bilinear, K->C), which bounds every cost of the run.
 *
 * Invariants:
 *  - Every cost compared is computed with the reference's operations
 *    (kern_successor, kern_lookup_index, kern_lookup_value: those of
 *    dp.c node_cost), and the result is the first of the least cost, as
 *    the reference loop's strict < leaves it.  A control is left out
 *    only where a lower bound of its cost exceeds a cost already found by
 *    margins far above rounding (4e-12 of the cost and 1e-12 of P's
 *    terms, as in kernel_avx512.c), so it can be neither the minimum nor
 *    a tie of it.
 *  - A run holds exactly the controls that read its node or cell.  The
 *    lookup's indices are monotone in the control (every operation from
 *    the control to an index is, under IEEE rounding), so those controls
 *    form an interval.  The walk starts from a control's exact indices
 *    and predicts each run's end from the affine positions; where a
 *    prediction falls within eps of a control (eps, some 10^4 times the
 *    positions' rounding and at least 1e-9 of a control, as
 *    kernel_avx512.c's), it takes the end from the exact indices of the
 *    controls there instead.
 */
#include "internal.h"

#include <float.h>
#include <math.h>

/* Compiled for AVX2 and the baseline ISA where GCC or Clang support
 * target_clones (AVX2's rounding instructions take floor and ceil), and
 * the loader picks one; elsewhere portable C.  Scalar code either way. */
#if defined(JDT_HAVE_TARGET_CLONES)
#define RUNS_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RUNS_CLONES
#endif
/* the pieces inlined into each clone */
#if defined(__GNUC__)
#define RUNS_INL static inline __attribute__((always_inline))
#else
#define RUNS_INL static inline
#endif
/* floor and ceil of |x| < 2^51 without a call or a branch (ceil and
 * floor are libm calls on baseline x86-64, and a branch on their
 * rounding is taken at random): the sum with 1.5 2^52 rounds x to an
 * integer next to it (the nearest in round-to-nearest, a neighbour in any
 * rounding mode), then a step where that lies on the wrong side.  Where
 * doubles are evaluated in a wider format (FLT_EVAL_METHOD not 0), libm's. */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
static inline double ffloor(double x)
{
    const double r = (x + 0x1.8p52) - 0x1.8p52;
    return r - (double)(r > x);
}

static inline double fceil(double x)
{
    const double r = (x + 0x1.8p52) - 0x1.8p52;
    return r + (double)(r < x);
}
#else
static inline double ffloor(double x)
{
    return floor(x);
}

static inline double fceil(double x)
{
    return ceil(x);
}
#endif

static inline double dmin(double a, double b)
{
    return a < b ? a : b;
}

static inline double dmax(double a, double b)
{
    return a > b ? a : b;
}

/* x within [-4, top + 4] (NaN to -4) */
static inline double clampc(double x, double top)
{
    return dmin(x > -4.0 ? x : -4.0, top + 4.0);
}

void kern_runs_row_init(const kern_grid *K, double inv_a1, double q2, kern_runs_row *r)
{
    const double a = K->hu * inv_a1;
    const double wabs = fabs(K->wmin) > fabs(K->wmax) ? fabs(K->wmin) : fabs(K->wmax);
    r->bw = K->dt * a * K->ihw;
    r->bt = K->half_dt2 * a * K->ihth;
    r->ibw = 1.0 / r->bw;
    r->ibt = 1.0 / r->bt;
    r->gw = fabs(r->ibw);
    r->gt = fabs(r->ibt);
    r->sg = inv_a1 > 0.0 ? 1.0 : -1.0;
    r->dc = (K->dt * q2) * (a * a);
    r->idc = 1.0 / r->dc;
    r->a1 = 1.0 / inv_a1;
    r->iq2 = 1.0 / q2;
    /* as kernel_avx512.c runs_setup: the magnitudes (in nodes) that a
     * position's rounding scales with */
    r->mw = 3.0 * (fabs(K->wmin) + fabs(K->wmax)) * K->ihw + (double)K->nw;
    r->mt = (3.0 * (fabs(K->thmin) + fabs(K->thmax)) + 2.0 * wabs * K->dt) * K->ihth +
            (double)K->nth;
    r->tmag = fabs(K->tau[0]) + fabs(K->tau[K->nu - 1]);
    r->ok = (K->interp == JDT_INTERP_NEAREST || K->C) && isfinite(r->bw) && isfinite(r->bt) &&
            r->bw != 0.0 && r->bt != 0.0 &&
            kern_runs_take(fabs(r->bw) + fabs(r->bt), K->nu) && r->dc > 0x1p-1000 &&
            r->dc < INFINITY && isfinite(r->idc) && isfinite(r->a1) && isfinite(r->iq2);
}

/* The lookup's node or cell of control u, as the flat index i nw + j. */
RUNS_INL int32_t key_of(const kern_grid *K, const kern_node *nd, double thw, int32_t u,
                             int32_t *i, int32_t *j)
{
    double P, xc, yc, ux, uy;
    (void)kern_successor(K, nd, thw, u, &P, &xc, &yc);
    kern_lookup_index(K, K->interp == JDT_INTERP_NEAREST, xc, yc, &ux, &uy, i, j);
    return *i * K->nw + *j;
}

/* The exact cost of control u: node_cost's. */
RUNS_INL double cost_of(const kern_grid *K, const double *V, const kern_node *nd,
                             double thw, int32_t u)
{
    double P, xc, yc, ux = 0.0, uy = 0.0;
    int32_t i, j;
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    const int in = kern_successor(K, nd, thw, u, &P, &xc, &yc);
    kern_lookup_index(K, nearest, xc, yc, &ux, &uy, &i, &j);
    return in ? K->dt * P + kern_lookup_value(K, nearest, V, ux, uy, i, j) : INFINITY;
}

/* A cost b widened by the search's margins (4e-12 of it, and tM for the
 * rounding of P's terms): every cost that rounds to within them of b is
 * at most this (kernel_avx512.c cost_thr). */
static inline double thr(double b, double tM)
{
    return b + 4e-12 * fabs(b) + tM;
}

/* The first of the least: cost c at control u against (*best, *arg). */
static inline void keep(double c, int32_t u, double *best, int32_t *arg)
{
    if (c < *best || (c == *best && u < *arg)) {
        *best = c;
        *arg = u;
    }
}

typedef struct run {
    int32_t a, e; /* its controls */
    int32_t k;    /* its node or cell, i nw + j */
    double lb;    /* dt P at its control nearest P's vertex + V or K->C */
} run;

/* The node's constants for the search. */
typedef struct node_c {
    double thw, Aw, At, eps, uv, ru, dv, tM;
    double hs; /* the next crossing: a position at index + hs */
    int32_t iru; /* ru as an integer */
    int32_t itop, jtop; /* the last index on each axis (n - 1 or n - 2) */
} node_c;

/* Every cost of run R that can reach or tie the minimum, into (*best,
 * *arg): from its control nearest P's vertex outwards while the bound
 * dt P + V (or the cell minimum) is within the margins of *best. */
RUNS_INL void scan_run(const kern_grid *K, const double *V, const double *L, const kern_runs_row *r,
                     const kern_node *nd, const node_c *c, const run *R, double *best,
                     int32_t *arg)
{
    const double v = L[R->k];
    const int32_t x0 = c->iru < R->a ? R->a : c->iru > R->e ? R->e : c->iru;
    int32_t y;
    keep(cost_of(K, V, nd, c->thw, x0), x0, best, arg);
    for (y = x0 - 1; y >= R->a; y--) {
        const double d = (double)y - c->uv;
        if (c->dv + r->dc * (d * d) + v > thr(*best, c->tM))
            break;
        keep(cost_of(K, V, nd, c->thw, y), y, best, arg);
    }
    for (y = x0 + 1; y <= R->e; y++) {
        const double d = (double)y - c->uv;
        if (c->dv + r->dc * (d * d) + v > thr(*best, c->tM))
            break;
        keep(cost_of(K, V, nd, c->thw, y), y, best, arg);
    }
}

/* Bilinear: scan_run with a tighter bound than the cell's minimum.
 * Along run R the successor stays in cell (i, j) and its real positions
 * are affine in the control, so the blend of the four corners is a
 * quadratic in the control, and so is dt P + blend: its least value over
 * the run, less a margin M for the positions' rounding (eps of a control,
 * times the corners' spread) and for the sums' (1e-12 of their terms),
 * bounds every cost of the run.  The run is passed over where that bound
 * exceeds the margins of *best, and a control is costed only where the
 * quadratic at it, less M, is within them.  A cell with a corner at +inf
 * keeps the cell minimum's bound (scan_run). */
RUNS_INL void scan_cell(const kern_grid *K, const double *V, const double *L,
                        const kern_runs_row *r, const kern_node *nd, const node_c *c,
                        const run *R, double *best, int32_t *arg)
{
    const int32_t nw = K->nw, i = R->k / nw, j = R->k - i * nw;
    const double *v0 = V + R->k;
    const double v00 = v0[0], v01 = v0[1], v10 = v0[nw], v11 = v0[nw + 1];
    const double vmax = dmax(dmax(v00, v01), dmax(v10, v11));
    const double vmin = dmin(dmin(v00, v01), dmin(v10, v11));
    double xm, h, fxm, fym, e1, e2, D, Bm, B1, B2, sv, A0, A1, A2, M, lo;
    int32_t y;
    if (!(vmax < INFINITY)) {
        scan_run(K, V, L, r, nd, c, R, best, arg);
        return;
    }
    /* about the run's middle xm, s = x - xm in [-h, h] */
    xm = 0.5 * ((double)R->a + (double)R->e);
    h = 0.5 * ((double)R->e - (double)R->a);
    fxm = (c->At + r->bt * xm) - (double)i;
    fym = (c->Aw + r->bw * xm) - (double)j;
    e1 = v01 - v00;
    e2 = v10 - v00;
    D = (v11 - v10) - e1;
    /* the blend v00 + e1 fy + e2 fx + D fx fy, with fx = fxm + bt s and
     * fy = fym + bw s */
    Bm = v00 + e1 * fym + e2 * fxm + D * (fxm * fym);
    B1 = e1 * r->bw + e2 * r->bt + D * (fxm * r->bw + fym * r->bt);
    B2 = D * (r->bt * r->bw);
    /* plus dt P = dv + dc (s - sv)^2 */
    sv = c->uv - xm;
    A2 = r->dc + B2;
    A1 = B1 - 2.0 * r->dc * sv;
    A0 = (c->dv + Bm) + r->dc * (sv * sv);
    M = 4.0 * (c->eps * (fabs(r->bw) + fabs(r->bt))) * (vmax - vmin) +
        1e-12 * ((fabs(vmax) + fabs(c->dv)) + r->dc * (sv * sv + h * h) + fabs(B1) * h +
                 fabs(B2) * (h * h) + fabs(A1) * h + fabs(A2) * (h * h));
    if (A2 > 0.0) {
        const double s0 = dmin(dmax((0.0 - A1) / (2.0 * A2), -h), h);
        lo = A0 + s0 * (A1 + A2 * s0);
    } else {
        lo = dmin(A0 - h * (A1 - A2 * h), A0 + h * (A1 + A2 * h));
    }
    if (lo - M > thr(*best, c->tM))
        return;
    for (y = R->a; y <= R->e; y++) {
        const double sy = (double)y - xm;
        /* a NaN bound keeps the control */
        if (!(A0 + sy * (A1 + A2 * sy) - M > thr(*best, c->tM)))
            keep(cost_of(K, V, nd, c->thw, y), y, best, arg);
    }
}

/* A run's costs by its lookup's scan. */
RUNS_INL void scan_any(const kern_grid *K, const double *V, const double *L,
                       const kern_runs_row *r, const kern_node *nd, const node_c *c,
                       const run *R, double *best, int32_t *arg)
{
    if (K->interp == JDT_INTERP_NEAREST)
        scan_run(K, V, L, r, nd, c, R, best, arg);
    else
        scan_cell(K, V, L, r, nd, c, R, best, arg);
}

/* The crossings of one axis from index i (offset A, 1/slope ib, g
 * controls apart) in the walk [wl, wh]: the first control past each
 * into out (at most KERN_RUNS_MAX), their count returned; *amb set where
 * a crossing lies within eps of a control (or the model disagrees with
 * wl's exact index).  None past the clamped edge the index moves
 * towards. */
RUNS_INL int32_t crossings(const node_c *c, double sg, int32_t i, int32_t top, double A,
                         double ib, double g, int32_t wl, int32_t wh, int32_t *out, int *amb)
{
    const int32_t room = sg > 0.0 ? top - i : i;
    const double end = (double)wh + c->eps;
    double x = ((double)i + c->hs - A) * ib;
    int32_t n = 0;
    if (!(x - c->eps > (double)wl)) {
        *amb |= room > 0;
        return 0;
    }
    while (n < room && x <= end) {
        const double fl = ffloor(x);
        if (n == KERN_RUNS_MAX || !(x - fl > c->eps && (fl + 1.0) - x > c->eps)) {
            *amb = 1;
            return n;
        }
        out[n++] = (int32_t)fl + 1;
        x += g;
    }
    return n;
}

/* Run nr: controls [a, e] reading node or cell k; its bound, and the
 * first of the least bound in *m. */
RUNS_INL void add_run(const node_c *c, const kern_runs_row *r, const double *L, run *runs,
                      int32_t nr, int32_t a, int32_t e, int32_t k, double *lbm, double *lb2,
                      int32_t *m)
{
    run *R = &runs[nr];
    const int32_t xc = c->iru < a ? a : c->iru > e ? e : c->iru;
    const double d = (double)xc - c->uv;
    const double lb = c->dv + r->dc * (d * d) + L[k];
    const int lt = lb < *lbm;
    R->a = a;
    R->e = e;
    R->k = k;
    R->lb = lb;
    /* the least and the second least */
    *lb2 = lt ? *lbm : dmin(*lb2, lb);
    *lbm = lt ? lb : *lbm;
    *m = lt ? nr : *m;
}

/* A node's set-up for the walk: its constants, the first cost b at
 * control u, the walk's controls [wl, wh] and the exact indices of wl;
 * ok = 0 where the search does not take the node.  In three steps
 * (prep1, prep2, prep3) with selects rather than branches, so that a
 * row's set-ups, each a chain of dependent operations and table reads,
 * overlap step by step (kern_runs_rows). */
typedef struct runs_prep {
    node_c c;
    double b, wl, wh, flo, fhi;
    int32_t u, i0, j0, k0, i1, j1;
    int ok;
} runs_prep;

typedef char runs_prep_fits[sizeof(runs_prep) <= KERN_RUNS_PREP ? 1 : -1];

/* The cut of [wl, wh] around P's vertex to the controls where dt P + v
 * can reach the cost b at control u (with the margins; u kept), where
 * the cut is finite. */
RUNS_INL void cut_by(const node_c *c, const kern_runs_row *r, double b, double v, double u,
                          double top, double *wl, double *wh)
{
    const double t0 = thr(b, c->tM);
    const double rhs = ((t0 - v) - c->dv) + 1e-12 * (fabs(v) + fabs(c->dv));
    const double rho = sqrt(dmax(rhs * r->idc, 0.0));
    const double del = 1e-9 * ((1.0 + fabs(c->uv)) + rho) + c->eps;
    const int cut = b < INFINITY && v > -INFINITY && rho - rho == 0.0;
    const double l = dmin(fceil(clampc((c->uv - rho) - del, top)), u),
                 h = dmax(ffloor(clampc((c->uv + rho) + del, top)), u);
    *wl = cut ? dmax(*wl, l) : *wl;
    *wh = cut ? dmin(*wh, h) : *wh;
}

/* Step 1: the constants, the controls surely in the box, and the first
 * cost b at P's vertex clamped into them (+inf where there are none). */
RUNS_INL void prep1(const kern_grid *K, const double *V, const kern_runs_row *r,
                         const kern_node *nd, int32_t lo, int32_t hi, runs_prep *p)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    const double dt = K->dt, q0 = nd->q[0], q1 = nd->q[1], q2 = nd->q[2];
    const double alpha0 = (K->tau[0] - nd->a0) * nd->inv_a1;
    const double tmag = r->tmag + fabs(nd->a0);
    const double top = (double)(K->nu - 1);
    node_c c;
    c.thw = nd->th + nd->w * dt;
    c.Aw = (nd->w + dt * alpha0 - K->wmin) * K->ihw;
    c.At = (c.thw + K->half_dt2 * alpha0 - K->thmin) * K->ihth;
    /* eps, in controls: kernel_avx512.c runs_prep's */
    c.eps = 1e-11 * (((r->mw + fabs(c.Aw)) * r->gw + (r->mt + fabs(c.At)) * r->gt) +
                     ((double)K->nu + tmag * K->ihu)) +
            1e-9;
    {
        /* P's vertex: alpha av, control uv; over controls x, dt P = dv +
         * dc (x - uv)^2; the costs' rounding, far inside tM */
        const double av = (0.0 - q1) * (0.5 * r->iq2);
        const double A = fabs(av) + (tmag + tmag) * fabs(nd->inv_a1);
        c.uv = ((av * r->a1 + nd->a0) - K->tau[0]) * K->ihu;
        c.dv = dt * (q0 + av * (q1 + av * q2));
        c.tM = 1e-12 * (dt * ((fabs(q0) + fabs(q1) * A) + q2 * (A * A)));
    }
    p->ok = c.eps < 0.25 && fabs(c.uv) < 0x1p50 && c.tM - c.tM == 0.0 && c.dv - c.dv == 0.0 &&
            c.Aw - c.Aw == 0.0 && c.At - c.At == 0.0;
    c.ru = ffloor(clampc(c.uv, top) + 0.5);
    c.iru = (int32_t)c.ru;
    c.hs = nearest ? 0.5 * r->sg : r->sg > 0.0 ? 1.0 : 0.0;
    c.itop = K->nth - (nearest ? 1 : 2);
    c.jtop = K->nw - (nearest ? 1 : 2);
    {
        const double xw0 = (0.0 - c.Aw) * r->ibw, xw1 = ((double)(K->nw - 1) - c.Aw) * r->ibw;
        const double xt0 = (0.0 - c.At) * r->ibt, xt1 = ((double)(K->nth - 1) - c.At) * r->ibt;
        /* clamped into [-4, nu + 3], so that the conversions are exact */
        const double flo = clampc(dmax(dmin(xw0, xw1), dmin(xt0, xt1)) + c.eps, top);
        const double fhi = clampc(dmin(dmax(xw0, xw1), dmax(xt0, xt1)) - c.eps, top);
        const double blo = dmax(fceil(flo), (double)lo), bhi = dmin(ffloor(fhi), (double)hi);
        const double u = dmin(dmax(dmax(dmin(c.ru, bhi), blo), 0.0), top);
        const double b0 = cost_of(K, V, nd, c.thw, (int32_t)u);
        p->b = blo <= bhi ? b0 : INFINITY;
        p->u = (int32_t)u;
        p->flo = flo;
        p->fhi = fhi;
    }
    p->c = c;
}

/* Step 2: no control x where dt P(x) + Vlow exceeds b (with the margins)
 * can reach the minimum; nor one more than a control outside the
 * controls surely in the box.  The exact indices of the walk's ends. */
RUNS_INL void prep2(const kern_grid *K, const kern_node *nd, const kern_runs_row *r,
                         int32_t lo, int32_t hi, double Vlow, runs_prep *p)
{
    const double top = (double)(K->nu - 1);
    double wl = (double)lo, wh = (double)hi;
    cut_by(&p->c, r, p->b, Vlow, (double)p->u, top, &wl, &wh);
    wl = dmax(wl, fceil(p->flo - 1.0) - 1.0);
    wh = dmin(wh, ffloor(p->fhi + 1.0) + 1.0);
    p->wl = wl;
    p->wh = wh;
    p->k0 = key_of(K, nd, p->c.thw, (int32_t)dmin(dmax(wl, 0.0), top), &p->i0, &p->j0);
    (void)key_of(K, nd, p->c.thw, (int32_t)dmin(dmax(wh, 0.0), top), &p->i1, &p->j1);
}

/* Step 3: a second cut where the band tables are (K->B).  The lookup's
 * indices are monotone in the control, so every node that the controls
 * [wl, wh] read lies in the rectangle of wl's and wh's indices (and the
 * cells' far side, bilinear): V over it is at least the band tables'
 * minimum over one band of rows and two windows of columns, as
 * kernel_avx512.c band_low takes it. */
RUNS_INL void prep3(const kern_grid *K, const kern_node *nd, const kern_runs_row *r,
                         double Vlow, runs_prep *p)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    const double top = (double)(K->nu - 1);
    const int32_t ia = p->i1 < p->i0 ? p->i1 : p->i0;
    const int32_t ib = (p->i1 < p->i0 ? p->i0 : p->i1) + (nearest ? 0 : 1);
    const int32_t ja = p->j1 < p->j0 ? p->j1 : p->j0;
    const int32_t jb = (p->j1 < p->j0 ? p->j0 : p->j1) + (nearest ? 0 : 1);
    const int narrow = jb - ja < 2 * KERN_BAND_NARROW;
    const int32_t wd = narrow ? KERN_BAND_NARROW : KERN_BAND_COLS;
    const int32_t j2 = jb - (wd - 1) > 0 ? jb - (wd - 1) : 0;
    double wl = p->wl, wh = p->wh, vb;
    if (!(K->B && p->b < INFINITY && wl < wh && ib - ia < K->brows &&
          jb - ja < 2 * KERN_BAND_COLS))
        return;
    {
        const double *B = narrow ? K->Bn : K->B;
        vb = dmin(B[ia * K->nw + ja], B[ia * K->nw + j2]);
    }
    cut_by(&p->c, r, p->b, dmax(vb, Vlow), (double)p->u, top, &wl, &wh);
    p->wh = wh;
    if (wl > p->wl) {
        p->wl = wl;
        p->k0 = key_of(K, nd, p->c.thw, (int32_t)wl, &p->i0, &p->j0);
    }
}

static inline void prep(const kern_grid *K, const double *V, const kern_runs_row *r,
                        const kern_node *nd, int32_t lo, int32_t hi, double Vlow, runs_prep *p)
{
    prep1(K, V, r, nd, lo, hi, p);
    prep2(K, nd, r, lo, hi, Vlow, p);
    prep3(K, nd, r, Vlow, p);
}

/* The walk over a node's set-up p, into *best and *arg; 0 where the
 * search does not take the node. */
RUNS_INL int walk(const kern_grid *K, const double *V, const kern_runs_row *r,
                const kern_node *nd, const runs_prep *p, double *best, int32_t *arg)
{
    const int nearest = K->interp == JDT_INTERP_NEAREST;
    const double *L = nearest ? V : K->C;
    const node_c c = p->c;
    const int32_t wl = (int32_t)p->wl, wh = (int32_t)p->wh;
    run runs[KERN_RUNS_MAX];
    double bst = INFINITY, lbm = INFINITY, lb2 = INFINITY;
    int32_t x, i = p->i0, j = p->j0, k = p->k0, nr = 0, m = -1, t, ag = -1;
    if (!p->ok)
        return 0;
    if (p->b < INFINITY) {
        bst = p->b;
        ag = p->u;
    }
    if (wl > wh) {
        *best = bst;
        *arg = ag;
        return 1;
    }
    /* the walk, from wl's exact indices: each axis's crossings in [wl,
     * wh] (controls |1/b| apart), merged into runs; where a crossing lies
     * within eps of a control, the runs from every control's exact
     * indices instead */
    {
        int32_t cw[KERN_RUNS_MAX + 1], ct[KERN_RUNS_MAX + 1];
        int32_t nwc, ntc, pw = 0, pt = 0;
        const int32_t sgi = r->sg > 0.0 ? 1 : -1, sgn = sgi * K->nw;
        int amb = 0;
        nwc = crossings(&c, r->sg, j, c.jtop, c.Aw, r->ibw, r->gw, wl, wh, cw, &amb);
        ntc = crossings(&c, r->sg, i, c.itop, c.At, r->ibt, r->gt, wl, wh, ct, &amb);
        x = wl;
        if (!amb && nwc + ntc < KERN_RUNS_MAX) {
            cw[nwc] = ct[ntc] = wh + 1; /* past the last */
            for (;;) {
                const int32_t a = cw[pw], q = ct[pt];
                const int32_t e1 = a < q ? a : q; /* the next run's first */
                const int aw = a == e1, at = q == e1;
                add_run(&c, r, L, runs, nr, x, e1 - 1, k, &lbm, &lb2, &m);
                nr++;
                if (e1 > wh)
                    break;
                pw += aw;
                pt += at;
                k += aw ? sgi : 0;
                k += at ? sgn : 0;
                x = e1;
            }
        } else {
            int32_t y;
            for (y = wl + 1; y <= wh + 1; y++) {
                const int32_t ky = y <= wh ? key_of(K, nd, c.thw, y, &i, &j) : -1;
                if (ky != k) {
                    if (nr == KERN_RUNS_MAX)
                        return 0; /* beyond kern_runs_take's count: not expected */
                    add_run(&c, r, L, runs, nr, x, y - 1, k, &lbm, &lb2, &m);
                    nr++;
                    x = y;
                    k = ky;
                }
            }
        }
    }
    if (m >= 0) {
        /* the run of the least bound first, then every run whose bound
         * is within the margins of the best cost so far (none where every
         * run reads +inf) */
        scan_any(K, V, L, r, nd, &c, &runs[m], &bst, &ag);
        if (lb2 <= thr(bst, c.tM))
            for (t = 0; t < nr; t++)
                if (t != m && runs[t].lb <= thr(bst, c.tM))
                    scan_any(K, V, L, r, nd, &c, &runs[t], &bst, &ag);
    }
    *best = bst;
    *arg = ag;
    return 1;
}

RUNS_CLONES
int kern_runs_node(const kern_grid *K, const double *V, const kern_runs_row *r,
                   const kern_node *nd, int32_t lo, int32_t hi, double Vlow,
                   double *best, int32_t *arg)
{
    runs_prep p;
    prep(K, V, r, nd, lo, hi, Vlow, &p);
    return walk(K, V, r, nd, &p, best, arg);
}

RUNS_CLONES
void kern_runs_rows(const kern_grid *K, const double *V, const kern_runs_row *r,
                    const kern_rows *R, double Vlow, double *best, int32_t *arg, void *work)
{
    runs_prep *p = (runs_prep *)work;
    kern_node nd;
    int32_t t;
    /* every set-up first, step by step, so that their latencies overlap;
     * then the walks */
    for (t = 0; t < R->n; t++)
        if (!R->kind || R->kind[t] == 1) {
            kern_rows_node(R, t, &nd);
            prep1(K, V, r, &nd, R->lo ? R->lo[t] : 0, R->hi ? R->hi[t] : K->nu - 1, &p[t]);
        }
    for (t = 0; t < R->n; t++)
        if (!R->kind || R->kind[t] == 1) {
            kern_rows_node(R, t, &nd);
            prep2(K, &nd, r, R->lo ? R->lo[t] : 0, R->hi ? R->hi[t] : K->nu - 1, Vlow, &p[t]);
        }
    for (t = 0; t < R->n; t++)
        if (!R->kind || R->kind[t] == 1) {
            kern_rows_node(R, t, &nd);
            prep3(K, &nd, r, Vlow, &p[t]);
        }
    for (t = 0; t < R->n; t++)
        if (!R->kind || R->kind[t] == 1) {
            kern_rows_node(R, t, &nd);
            if (!walk(K, V, r, &nd, &p[t], &best[t], &arg[t]))
                arg[t] = -2;
        }
}
