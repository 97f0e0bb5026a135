/*
 * dp.c - backward dynamic programming over (theta3, dtheta3) nodes.
 *
 * Invariants (the exhaustive-search test relies on every one of them):
 *  - t_k = duration * k / (N - 1), dt = duration / (N - 1); node i of an
 *    axis is min + i * step (exactly max for the last node); control c is
 *    tau3.min + c * tau3.step.
 *  - From a feasible node at stage k < N-1 with control u:
 *      alpha = (u - a0) * (1 / a1)
 *      theta' = theta + w dt + alpha * (0.5 dt^2),  w' = w + alpha dt
 *    cost = dt * P(alpha) + V_{k+1}(theta', w'), where the successor must lie
 *    in the grid box (else +inf) and V_{k+1} is read by lookup_cost().
 *  - V_{N-1}(theta, w) = 0 if |w| <= terminal_tol and the theta-lookup of
 *    the stage N-1 feasibility row is feasible (nearest node; or both
 *    weighted bracketing nodes), else +inf.  The stage N-1 slab stores the
 *    control minimising the instantaneous P.
 *  - Ties keep the lowest control index; no admissible control stores -1
 *    and V = +inf.  Nodes are independent, so any thread count gives the
 *    same bits.
 *  - Only V_k and V_{k+1} are in memory; each stage's slab goes to the
 *    policy file while the next stage is computed (two slabs), and before
 *    any checkpoint or the commit that counts it.
 */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef JDT_HAVE_OPENMP
#include <omp.h>
#endif

void jdt_solve_options_init(jdt_solve_options *o)
{
    if (o) {
        o->threads = 0;
        o->method = JDT_SOLVE_FAST;
        o->progress = NULL;
        o->userdata = NULL;
        o->checkpoint_s = 60.0;
        o->resume = 0;
        o->resumed_from = NULL;
    }
}

/* Rows a thread takes at a time in a stage, at most: runs of neighbouring
 * rows read neighbouring rows of V_{k+1} (the paper preset on two
 * threads: 6.15 s with 8, 5.94 s with 128, medians of four, A/B; the bytes
 * do not depend on it); at least four runs a thread a stage */
#define DP_CHUNK 128

typedef struct dp_ctx {
    const jdt_problem *p;
    task_ctx task;
    const jdt_axis *ath, *aw, *au;
    double hth, hw, hu, dt, half_dt2, tol;
    double idt, ihalf_dt2;          /* reciprocals, for node_fast's interval */
    int32_t nth, nw, nu;
    int32_t nwp;                    /* nw rounded up to 16: row arrays' length */
    int fast;                       /* node_fast for stages k < N-2 */
    int prune;                      /* the AVX-512 chunk kernel prunes
                                       chunks (JDT_KERNEL=nodes) */
    int rows;                       /* kern_rows_scan: a lane a node (the
                                       AVX-512 default) */
    int band;                       /* ... with the band-minimum bound */
    double *bandtmp;                /* kern_band's rows, nw + 16 a thread */
    int sruns;                      /* the run search in scalar C (runs.c) */
    int bound;                      /* node_fast prunes with the block-min
                                       bound (the portable kernel); the
                                       AVX-512 kernel scans the in-box
                                       interval, in chunks if `prune` */
    const unsigned char *term_feas; /* stage N-1 feasibility per theta node */
    double *bmin;                   /* block minima of V_{k+1} */
    double *win;                    /* window minima of V_{k+1} (kg.W), for
                                       the chunk pruning; or the two band
                                       tables (kg.B, kg.Bn), 2 nodes long */
    double vmin;                    /* minimum of V_{k+1} */
    int cells;                      /* the run search, bilinear: kg.C */
    double *cmin;                   /* kg.C, the cell minima */
    int rm_on;                      /* the row minima (kg.RM) */
    double *rowmin, *rm;            /* the stage's row minima (written by
                                       the stage loop) and kg.RM */
    int32_t nbth, nbw;
    kern_grid kg;                   /* the grid for kernel.c */
    const double *wnode;            /* dtheta3 node values */
    const double *c3n, *s3n;        /* cos and sin of the theta3 nodes */
} dp_ctx;

static int feas_table(const void *ud, int32_t i)
{
    return ((const unsigned char *)ud)[i];
}

static double terminal_cost(const dp_ctx *c, double th, double w)
{
    return terminal_ok(c->p, c->hth, c->tol, th, w, feas_table, c->term_feas)
               ? 0.0
               : INFINITY;
}

/* The state of one node: everything its controls share. */
typedef kern_node dp_node;

/* A worker's buffers: per-node a0, q0, q1 of a row and per-control costs. */
typedef struct dp_scratch {
    double *a0, *q0, *q1, *cost;
    /* a row's batch for the AVX-512 kernel (c->prune) */
    kern_node *nodes;
    int32_t *lo, *hi, *idx, *arg, *kind;
    double *best, *work;
    double *rwork; /* KERN_RWORK doubles (c->rows) */
    void *prep;    /* KERN_RUNS_PREP bytes a node (c->sruns) */
    uint32_t *mask;
} dp_scratch;

/* The exact cost of control u from a node, as the reference loop computes
 * it: +inf when the successor leaves the box. */
static inline double node_cost(const dp_ctx *c, const double *Vnext,
                               const dp_node *n, int32_t u, int to_terminal)
{
    const double tau3 = c->au->min + (double)u * c->hu;
    const double alpha = control_alpha(tau3, n->a0, n->inv_a1);
    const double P = n->q[0] + alpha * (n->q[1] + alpha * n->q[2]);
    double th2, w2;
    step_state(n->th, n->w, alpha, c->dt, c->half_dt2, &th2, &w2);
    if (!(th2 >= c->ath->min && th2 <= c->ath->max && w2 >= c->aw->min &&
          w2 <= c->aw->max))
        return INFINITY;
    return c->dt * P +
           (to_terminal ? terminal_cost(c, th2, w2)
                        : lookup_cost(Vnext, c->ath, c->hth, c->aw, c->hw,
                                      c->p->interp, th2, w2));
}

/* Reference: every control in [lo, hi], the lowest index wins ties. */
static inline void node_scan(const dp_ctx *c, const double *Vnext,
                             const dp_node *n, int32_t lo, int32_t hi,
                             int to_terminal, double *best, int32_t *arg)
{
    int32_t u;
    for (u = lo; u <= hi; u++) {
        const double cost = node_cost(c, Vnext, n, u, to_terminal);
        if (cost < *best) {
            *best = cost;
            *arg = u;
        }
    }
}

/* The successor's dtheta3 of control u, node_cost's operations. */
static inline double succ_w(const dp_ctx *c, const dp_node *n, int32_t u)
{
    const double tau3 = c->au->min + (double)u * c->hu;
    const double alpha = control_alpha(tau3, n->a0, n->inv_a1);
    double th2, w2;
    step_state(n->th, n->w, alpha, c->dt, c->half_dt2, &th2, &w2);
    return w2;
}

/* The first u in [0, nu - 1] whose successor's dtheta3 is >= x (up) or
 * <= x (down), nu if none; w2 must be monotone in u, increasing (up) or
 * decreasing (down), so that the test holds from some u on. */
static int32_t first_where(const dp_ctx *c, const dp_node *n, double x, int up)
{
    int32_t a = 0, b = c->nu;
    while (a < b) {
        const int32_t m = a + (b - a) / 2;
        const double w2 = succ_w(c, n, m);
        if (up ? w2 >= x : w2 <= x)
            b = m;
        else
            a = m + 1;
    }
    return a;
}

/* The controls [*lo, *hi] between the first and the last whose successor
 * dtheta3 (node_cost's operations) is within the terminal tolerance: every
 * other control's cost into the last stage is +inf (terminal_ok's first
 * test), so node_scan over them finds the same minimum and index.  Empty
 * (*lo = nu, *hi = -1) where none is.  Each of node_cost's operations is
 * monotone (IEEE rounding is), so w2 is monotone in u, increasing where
 * 1/a1 > 0: the controls form an interval whose ends two bisections find;
 * where a0 or 1/a1 is not finite, one pass over every control. */
static void terminal_span(const dp_ctx *c, const dp_node *n, int32_t *lo,
                          int32_t *hi)
{
    int32_t u, a = c->nu, b = -1;
    if (isfinite(n->a0) && isfinite(n->inv_a1) && n->inv_a1 != 0.0 && c->hu > 0.0) {
        const int up = n->inv_a1 > 0.0;
        /* increasing: from the first w2 >= -tol to the last w2 <= tol */
        a = first_where(c, n, up ? -c->tol : c->tol, up);
        b = first_where(c, n, up ? nextafter(c->tol, INFINITY) : nextafter(-c->tol, -INFINITY),
                        up) - 1;
        if (a > b) {
            a = c->nu;
            b = -1;
        }
    } else {
        for (u = 0; u < c->nu; u++) {
            if (fabs(succ_w(c, n, u)) <= c->tol) {
                a = u < a ? u : a;
                b = u;
            }
        }
    }
    *lo = a;
    *hi = b;
}

/* node_scan through the vectorised kernel: the same costs, the same
 * first-lowest argmin. */
static inline void node_scan_vec(const dp_ctx *c, const double *Vnext,
                                 const dp_node *n, int32_t lo, int32_t hi,
                                 double *cost, double *best, int32_t *arg)
{
    double b;
    const int32_t u = kern_scan(&c->kg, Vnext, n, lo, hi, cost, &b);
    if (b < *best) {
        *best = b;
        *arg = u;
    }
}

/* Minimum of the block-min table over the blocks covering node rows
 * [i0, i1] and columns [j0, j1]: a lower bound of V over that rectangle. */
static double block_min(const dp_ctx *c, int32_t i0, int32_t i1, int32_t j0,
                        int32_t j1)
{
    const int32_t b0 = i0 / DP_BLOCK, b1 = i1 / DP_BLOCK;
    const int32_t d0 = j0 / DP_BLOCK, d1 = j1 / DP_BLOCK;
    double m = INFINITY;
    int32_t a, b;
    /* a wide rectangle (long stages) is bounded by the stage minimum:
     * weaker, but O(1) */
    if ((int64_t)(b1 - b0 + 1) * (int64_t)(d1 - d0 + 1) > 32)
        return c->vmin;
    for (a = b0; a <= b1; a++)
        for (b = d0; b <= d1; b++) {
            const double v = c->bmin[(size_t)a * (size_t)c->nbw + (size_t)b];
            if (v < m)
                m = v;
        }
    return m;
}

/* Successor node range of control u (clamped into the box): the nearest
 * node, or the bracketing cell's two nodes, on each axis. */
static void succ_nodes(const dp_ctx *c, const dp_node *n, int32_t u,
                       int32_t *ilo, int32_t *ihi, int32_t *jlo, int32_t *jhi)
{
    const double tau3 = c->au->min + (double)u * c->hu;
    const double alpha = control_alpha(tau3, n->a0, n->inv_a1);
    double th2, w2;
    step_state(n->th, n->w, alpha, c->dt, c->half_dt2, &th2, &w2);
    th2 = th2 < c->ath->min ? c->ath->min : th2 > c->ath->max ? c->ath->max : th2;
    w2 = w2 < c->aw->min ? c->aw->min : w2 > c->aw->max ? c->aw->max : w2;
    if (c->p->interp == JDT_INTERP_NEAREST) {
        *ilo = *ihi = axis_nearest(c->ath, c->hth, th2);
        *jlo = *jhi = axis_nearest(c->aw, c->hw, w2);
    } else {
        double f;
        *ilo = axis_cell(c->ath, c->hth, th2, &f);
        *ihi = *ilo + 1;
        *jlo = axis_cell(c->aw, c->hw, w2, &f);
        *jhi = *jlo + 1;
    }
}

/* Control index interval whose alpha lies in [alo, ahi], widened by `pad`
 * controls on each side and clipped to the axis; returns 0 if empty. */
static int alpha_to_controls(const dp_ctx *c, const dp_node *n, double alo,
                             double ahi, int32_t pad, int32_t *lo, int32_t *hi)
{
    /* alpha(u) = A0 + A1 u in real arithmetic; the pad covers the rounding
     * of this and of the caller's reciprocals */
    const double A0 = (c->au->min - n->a0) * n->inv_a1;
    double u0 = (alo - A0) * n->inv_A1, u1 = (ahi - A0) * n->inv_A1;
    if (u0 > u1) {
        const double t = u0;
        u0 = u1;
        u1 = t;
    }
    if (!(u1 >= -(double)pad) || !(u0 <= (double)(c->nu - 1 + pad)))
        return 0;
    u0 = floor(u0) - pad;
    u1 = ceil(u1) + pad;
    *lo = u0 < 0.0 ? 0 : (int32_t)u0;
    *hi = u1 > (double)(c->nu - 1) ? c->nu - 1 : (int32_t)u1;
    return *lo <= *hi;
}

/* Step 1 of node_fast: 1 and the padded in-box interval [lo, hi] to scan,
 * or 0 with *best, *arg final (no control reaches the box, or a degenerate
 * node scanned by the reference loop). */
static int node_interval(const dp_ctx *c, const double *Vnext,
                         const dp_node *n, double *best, int32_t *arg,
                         int32_t *lo, int32_t *hi, double *alo_out,
                         double *ahi_out)
{
    const double dt = c->dt;
    const double *q = n->q;
    double alo, ahi, a;

    *best = INFINITY;
    *arg = -1;
    /* 1. in-box alpha range (both axes), then controls, padded */
    alo = (c->aw->min - n->w) * c->idt;
    ahi = (c->aw->max - n->w) * c->idt;
    a = (c->ath->min - n->th - n->w * dt) * c->ihalf_dt2;
    if (a > alo)
        alo = a;
    a = (c->ath->max - n->th - n->w * dt) * c->ihalf_dt2;
    if (a < ahi)
        ahi = a;
    if (!(isfinite(alo) && isfinite(ahi) && isfinite(n->inv_a1) &&
          q[2] > 0.0 && isfinite(q[0] + q[1] + q[2]))) {
        node_scan(c, Vnext, n, 0, c->nu - 1, 0, best, arg);
        return 0;
    }
    if (alo > ahi) {
        /* empty up to rounding: scan the few controls at the edge */
        const double m = 0.5 * (alo + ahi);
        alo = ahi = m;
    }
    *alo_out = alo;
    *ahi_out = ahi;
    return alpha_to_controls(c, n, alo, ahi, 2, lo, hi);
}

/* Exact pruning (same result as node_scan over every control):
 *  1. the controls whose successor can lie in the box form an interval;
 *  2. V over all their successors is >= Vlow, a block-min bound;
 *  3. P is a convex quadratic in the control, so once the control nearest
 *     P's vertex gives a cost `best`, only controls with
 *     dt P(u) + Vlow <= best can do better, and they form an interval
 *     around the vertex, found by the quadratic formula with margins far
 *     above rounding error;
 *  4. that interval is scanned exactly like the reference loop. */
static void node_fast(const dp_ctx *c, const double *Vnext, const dp_node *n,
                      double *cost, double *best, int32_t *arg)
{
    const double dt = c->dt;
    const double *q = n->q;
    double Vlow, Vsafe, av, Pv, amax, Pmax, b0, alo, ahi;
    int32_t lo, hi, u0, ilo, ihi, jlo, jhi, i2lo, i2hi, j2lo, j2hi;

    if (!node_interval(c, Vnext, n, best, arg, &lo, &hi, &alo, &ahi))
        return;
    if (!c->bound) {
        /* eight controls a step: scanning the whole in-box interval costs
         * less than the bound below (measured, README "Speed") */
        node_scan_vec(c, Vnext, n, lo, hi, cost, best, arg);
        return;
    }
    /* 2. lower bound of V over every successor of [lo, hi] (monotone in u) */
    succ_nodes(c, n, lo, &ilo, &ihi, &jlo, &jhi);
    succ_nodes(c, n, hi, &i2lo, &i2hi, &j2lo, &j2hi);
    Vlow = block_min(c, ilo < i2lo ? ilo : i2lo, ihi > i2hi ? ihi : i2hi,
                     jlo < j2lo ? jlo : j2lo, jhi > j2hi ? jhi : j2hi);
    if (!(Vlow < INFINITY))
        return; /* every successor is infeasible */
    Vsafe = Vlow - 1e-12 * fabs(Vlow);
    /* 3. the control nearest the vertex of P */
    av = -q[1] / (2.0 * q[2]);
    {
        const double A0 = (c->au->min - n->a0) * n->inv_a1;
        const double A1 = c->hu * n->inv_a1;
        const double uv = (av - A0) / A1;
        u0 = uv <= (double)lo ? lo : uv >= (double)hi ? hi : (int32_t)floor(uv + 0.5);
    }
    b0 = node_cost(c, Vnext, n, u0, 0);
    if (!(b0 < INFINITY)) {
        node_scan_vec(c, Vnext, n, lo, hi, cost, best, arg);
        return;
    }
    Pv = q[0] + av * (q[1] + av * q[2]);
    amax = fabs(alo) > fabs(ahi) ? fabs(alo) : fabs(ahi);
    if (fabs(av) > amax)
        amax = fabs(av);
    Pmax = (b0 - Vsafe) / dt +
           1e-12 * ((fabs(b0) + fabs(Vsafe)) / dt + fabs(q[0]) +
                    fabs(q[1]) * amax + q[2] * amax * amax);
    {
        const double d = (Pmax - Pv) / q[2];
        const double half = d > 0.0 ? sqrt(d) : 0.0;
        int32_t l2, h2i;
        if (!alpha_to_controls(c, n, av - half, av + half, 1, &l2, &h2i)) {
            l2 = h2i = u0;
        }
        if (l2 < lo)
            l2 = lo;
        if (h2i > hi)
            h2i = hi;
        if (u0 < l2)
            l2 = u0;
        if (u0 > h2i)
            h2i = u0;
        node_scan_vec(c, Vnext, n, l2, h2i, cost, best, arg);
    }
}

/* Node j of a row whose states kern_states left in sc (th, inv_a1 and
 * q[2] are the row's). */
static void row_node(const dp_ctx *c, const dp_scratch *sc, int32_t j,
                     dp_node *n)
{
    n->w = c->wnode[j];
    n->a0 = sc->a0[j];
    n->q[0] = sc->q0[j];
    n->q[1] = sc->q1[j];
}

/* Node j of a row that the row kernel does not scan: +inf and -1 where
 * no control reaches the box (kind 0), the reference loop where the node
 * is degenerate (kind 2). */
static void row_rest(const dp_ctx *c, const double *Vnext, const dp_scratch *sc,
                     const dp_node *n0, int32_t j, double *V, int16_t *ctrl)
{
    dp_node n = *n0;
    double best = INFINITY;
    int32_t arg = -1;
    if (sc->kind[j] != 0) {
        row_node(c, sc, j, &n);
        node_scan(c, Vnext, &n, 0, c->nu - 1, 0, &best, &arg);
    }
    V[j] = best;
    ctrl[j] = (int16_t)arg;
}

/* The common part of a row's kern_rows: its state, its nodes' w, a0,
 * q0, q1 and the scratch's intervals and kinds. */
static void row_load(const dp_ctx *c, const dp_scratch *sc, const dp_node *n0, kern_rows *R)
{
    memset(R, 0, sizeof *R);
    R->th = n0->th;
    R->inv_a1 = n0->inv_a1;
    R->inv_A1 = n0->inv_A1;
    R->q2 = n0->q[2];
    R->w = c->wnode;
    R->a0 = sc->a0;
    R->q0 = sc->q0;
    R->q1 = sc->q1;
    R->lo = sc->lo;
    R->hi = sc->hi;
    R->kind = sc->kind;
    R->n = c->nw;
}

/* The row's nodes through kern_rows_scan (a lane a node): their
 * intervals in one pass (kern_intervals, node_interval's operations),
 * degenerate nodes by the reference loop. */
static void rows_scan(const dp_ctx *c, const double *Vnext, const dp_scratch *sc,
                      const dp_node *n0, double *V, int16_t *ctrl, double *rmin)
{
    kern_rows R;
    int32_t j;
    row_load(c, sc, n0, &R);
    R.work = sc->work; /* 16 nw doubles: >= 3 (nw + 7) as nw >= 2 */
    R.vmin = NULL;
    R.rwork = sc->rwork;
    if (kern_isa_lanes8(c->kg.isa) && kern_row_ok(&R)) {
        /* the AVX-512 kernel takes each node's interval itself, with
         * kern_intervals' operations, and gives a node of its kind 0 +inf
         * and -1 and one of its kind 2 every control (kernel_avx512.c
         * rows_interval): every node as kind 1 */
        R.lo = R.hi = R.kind = NULL;
        /* the kernel writes V itself: the row's least with it */
        R.vmin = rmin;
    } else {
        kern_intervals(&c->kg, &R, sc->a0, c->nwp, sc->lo, sc->hi, sc->kind);
    }
    kern_rows_scan(&c->kg, Vnext, &R, V, sc->arg, sc->cost);
    {
        /* the common row, every node scanned: its controls as int16 in
         * one pass that vectorises */
        int32_t other = 0;
        if (R.kind)
            for (j = 0; j < c->nw; j++)
                other |= sc->kind[j] ^ 1;
        if (!other) {
            for (j = 0; j < c->nw; j++)
                ctrl[j] = (int16_t)sc->arg[j];
            return;
        }
    }
    for (j = 0; j < c->nw; j++) {
        if (sc->kind[j] == 1)
            ctrl[j] = (int16_t)sc->arg[j];
        else
            row_rest(c, Vnext, sc, n0, j, V, ctrl);
    }
}

/* A row through the run search in scalar C (runs.c), which the row r
 * takes; a node the search leaves (degenerate ones among them) goes to
 * node_fast. */
static void sruns_row(const dp_ctx *c, const double *Vnext, const dp_scratch *sc,
                      const dp_node *n0, const kern_runs_row *r, double *V, int16_t *ctrl)
{
    kern_rows R;
    int32_t j;
    row_load(c, sc, n0, &R);
    /* no intervals: the search takes each node's in-box controls from its
     * own positions (runs.c prep2) */
    R.lo = R.hi = R.kind = NULL;
    kern_runs_rows(&c->kg, Vnext, r, &R, c->vmin, sc->best, sc->arg, sc->prep);
    for (j = 0; j < c->nw; j++) {
        if (sc->arg[j] != -2) {
            V[j] = sc->best[j];
            ctrl[j] = (int16_t)sc->arg[j];
        } else {
            /* node_fast takes a degenerate node to the reference loop */
            dp_node n = *n0;
            double best = INFINITY;
            int32_t arg = -1;
            row_node(c, sc, j, &n);
            node_fast(c, Vnext, &n, sc->cost, &best, &arg);
            V[j] = best;
            ctrl[j] = (int16_t)arg;
        }
    }
}

/* One theta row of stage k: fills V[j] and ctrl[j] for all dtheta3 nodes.
 * Returns 1 if the row's state is feasible. */
static int dp_row(const dp_ctx *c, int32_t k, const task_at *at, int32_t i,
                  const double *Vnext, double *V, int16_t *ctrl,
                  const dp_scratch *sc, double *rmin)
{
    const jdt_problem *p = c->p;
    const int32_t N = p->grid.stages;
    const int last = (k == N - 1), to_terminal = (k == N - 2);
    const int fast = c->fast && !last && !to_terminal;
    dp_node n;
    task_row r;
    int32_t j;

    n.th = axis_node(c->ath, c->hth, i);
    if (!task_row_eval_at(&c->task, at, n.th, c->c3n[i], c->s3n[i], 0, &r)) {
        for (j = 0; j < c->nw; j++) {
            V[j] = INFINITY;
            ctrl[j] = -1;
        }
        *rmin = INFINITY;
        return 0;
    }
    n.inv_a1 = 1.0 / r.a1;
    n.inv_A1 = 1.0 / (c->hu * n.inv_a1);
    if (fast || (c->fast && (to_terminal || last))) {
        /* the row's node states in one vectorised pass */
        const double *e = p->criterion == JDT_CRITERION_P1 ? r.taud1 : r.tau1;
        kern_states(&c->task, &r, p->criterion, c->wnode, c->nwp, sc->a0,
                    sc->q0, sc->q1);
        n.q[2] = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        if (last) {
            /* the instantaneous P's first minimum (V as the row's
             * scratch); the terminal cost */
            kern_last_row(c->au->min, c->hu, c->nu, n.inv_a1, n.q[2], c->nw, sc->a0,
                          sc->q0, sc->q1, V, ctrl);
            for (j = 0; j < c->nw; j++)
                V[j] = fabs(c->wnode[j]) <= c->tol ? 0.0 : INFINITY;
            return 1;
        }
        if (to_terminal) {
            /* into the last stage: the controls whose dtheta3 can meet
             * the terminal tolerance */
            for (j = 0; j < c->nw; j++) {
                double best = INFINITY;
                int32_t arg = -1, lo, hi;
                row_node(c, sc, j, &n);
                terminal_span(c, &n, &lo, &hi);
                node_scan(c, Vnext, &n, lo, hi, 1, &best, &arg);
                V[j] = best;
                ctrl[j] = (int16_t)arg;
            }
            return 1;
        }
        if (c->rows) {
            rows_scan(c, Vnext, sc, &n, V, ctrl, rmin);
            return 1;
        }
        if (c->prune) {
            /* the row's scans as one batch (kern_scan_batch) */
            int32_t m = 0, t;
            for (j = 0; j < c->nw; j++) {
                double best, alo, ahi;
                int32_t arg;
                row_node(c, sc, j, &n);
                if (node_interval(c, Vnext, &n, &best, &arg, &sc->lo[m],
                                  &sc->hi[m], &alo, &ahi)) {
                    sc->nodes[m] = n;
                    sc->idx[m++] = j;
                } else {
                    V[j] = best;
                    ctrl[j] = (int16_t)arg;
                }
            }
            kern_scan_batch(&c->kg, Vnext, sc->nodes, sc->lo, sc->hi, m,
                            sc->best, sc->arg, sc->cost, sc->work, sc->mask);
            for (t = 0; t < m; t++) {
                V[sc->idx[t]] = sc->best[t];
                ctrl[sc->idx[t]] = (int16_t)sc->arg[t];
            }
            return 1;
        }
        if (c->sruns) {
            kern_runs_row rr;
            kern_runs_row_init(&c->kg, n.inv_a1, n.q[2], &rr);
            if (rr.ok) {
                sruns_row(c, Vnext, sc, &n, &rr, V, ctrl);
                return 1;
            }
        }
        for (j = 0; j < c->nw; j++) {
            double best = INFINITY;
            int32_t arg = -1;
            row_node(c, sc, j, &n);
            node_fast(c, Vnext, &n, sc->cost, &best, &arg);
            V[j] = best;
            ctrl[j] = (int16_t)arg;
        }
        return 1;
    }
    for (j = 0; j < c->nw; j++) {
        task_state s;
        double best = INFINITY;
        int32_t arg = -1;
        n.w = axis_node(c->aw, c->hw, j);
        task_state_eval(&c->task, &r, n.w, &s);
        criterion_quad(p->criterion, &r, &s, n.q);
        n.a0 = s.a0;
        if (last) {
            /* the instantaneous P over every control */
            int32_t u;
            for (u = 0; u < c->nu; u++) {
                const double tau3 = c->au->min + (double)u * c->hu;
                const double alpha = control_alpha(tau3, n.a0, n.inv_a1);
                const double P = n.q[0] + alpha * (n.q[1] + alpha * n.q[2]);
                if (P < best) {
                    best = P;
                    arg = u;
                }
            }
            best = fabs(n.w) <= c->tol ? 0.0 : INFINITY;
        } else {
            node_scan(c, Vnext, &n, 0, c->nu - 1, to_terminal, &best, &arg);
        }
        V[j] = best;
        ctrl[j] = (int16_t)arg;
    }
    return 1;
}

/* Cell minima of a finished stage's cost-to-go (kern_grid.C). */
static void build_cells(dp_ctx *c, const double *V, int threads)
{
    int32_t i;
    (void)threads;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (i = 0; i < c->nth - 1; i++)
        kern_window(V, c->nw, 2, i, c->cmin + (size_t)i * (size_t)c->nw);
    c->kg.C = c->cmin;
}

/* The share of rows the run search takes (kern_runs_take), in a sample:
 * 17 theta3 nodes at 5 times. */
static double runs_share(const dp_ctx *c)
{
    const double per = c->hu * (c->dt / c->hw + c->half_dt2 / c->hth);
    int h, m, seen = 0, ok = 0;
    for (h = 0; h < 5; h++) {
        const double t = 0.25 * (double)h * c->p->path.duration;
        for (m = 0; m <= 16; m++) {
            const int32_t i = (int32_t)((int64_t)(c->nth - 1) * m / 16);
            task_row r;
            if (!task_row_eval(&c->task, t, axis_node(c->ath, c->hth, i), &r))
                continue;
            seen++;
            ok += kern_runs_take(per / fabs(r.a1), c->nu);
        }
    }
    return seen ? (double)ok / (double)seen : 0.0;
}

/* Block minima of a finished stage's cost-to-go (for node_fast). */
static void build_block_min(dp_ctx *c, const double *V, int threads)
{
    int32_t a;
    (void)threads;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (a = 0; a < c->nbth; a++) {
        int32_t b;
        for (b = 0; b < c->nbw; b++) {
            double m = INFINITY;
            int32_t i, j;
            for (i = a * DP_BLOCK; i < (a + 1) * DP_BLOCK && i < c->nth; i++)
                for (j = b * DP_BLOCK; j < (b + 1) * DP_BLOCK && j < c->nw; j++) {
                    const double v = V[(size_t)i * (size_t)c->nw + (size_t)j];
                    if (v < m)
                        m = v;
                }
            c->bmin[(size_t)a * (size_t)c->nbw + (size_t)b] = m;
        }
    }
    {
        size_t q, nb = (size_t)c->nbth * (size_t)c->nbw;
        double m = INFINITY;
        for (q = 0; q < nb; q++)
            if (c->bmin[q] < m)
                m = c->bmin[q];
        c->vmin = m;
    }
}

/* Window minima of a finished stage's cost-to-go (kern_grid.W): the
 * minimum of V over KERN_WIN x KERN_WIN nodes from each (i, j). */
static void build_window_min(dp_ctx *c, const double *V, int threads)
{
    const int32_t win = KERN_WIN(c->p->interp);
    int32_t i;
    (void)threads;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (i = 0; i <= c->nth - win; i++)
        kern_window(V, c->nw, win, i, c->win + (size_t)i * (size_t)c->nw);
}

/* Band minima of a finished stage's cost-to-go (kern_grid.B), and its
 * minimum. */
static void build_band(dp_ctx *c, const double *V, int threads)
{
    const int32_t rows = c->kg.brows;
    const size_t nodes = (size_t)c->nth * (size_t)c->nw;
    double m = INFINITY;
    int32_t i;
    (void)threads;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (i = 0; i < c->nth; i++) {
#ifdef JDT_HAVE_OPENMP
        double *tmp = c->bandtmp + (size_t)omp_get_thread_num() * (size_t)(c->nw + KERN_BAND_COLS);
#else
        double *tmp = c->bandtmp;
#endif
        kern_band(V, c->nth, c->nw, rows, i, c->win + (size_t)i * (size_t)c->nw,
                  c->win + nodes + (size_t)i * (size_t)c->nw, tmp);
    }
    /* every node lies in some B[i nw + j], j a multiple of the width */
    for (i = 0; i < c->nth; i++) {
        const double *out = c->win + (size_t)i * (size_t)c->nw;
        int32_t j;
        for (j = 0; j < c->nw; j += KERN_BAND_COLS)
            m = out[j] < m ? out[j] : m;
    }
    c->kg.B = c->win;
    c->kg.Bn = c->win + nodes;
    c->kg.Vmin = m;
}

/* The minimum of a finished stage's cost-to-go (kern_grid.Vmin). */
static void build_vmin(dp_ctx *c, const double *V, int threads)
{
    double m = INFINITY;
    int32_t i;
    (void)threads;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : m)
#endif
    for (i = 0; i < c->nth; i++) {
        const double r = kern_min(&c->kg, V + (size_t)i * (size_t)c->nw, c->nw);
        m = r < m ? r : m;
        if (c->rm_on)
            c->rowmin[i] = r;
    }
    c->kg.Vmin = m;
}

/* The pruning tables of V_{k+1}, before stage k; vmin: V's minimum if
 * the caller has it (the stage loop's reduction), else NULL. */
static void build_bounds(dp_ctx *c, const double *V, int threads,
                         const double *vmin)
{
    if (c->bound)
        build_block_min(c, V, threads);
    if (c->kg.vlow) {
        if (vmin)
            c->kg.Vmin = *vmin;
        else
            build_vmin(c, V, threads);
        /* the row minima's windows for the run search's first cut; the
         * stage loop leaves the row minima (resume: build_vmin) */
        if (c->rm_on) {
            kern_rm_build(c->rowmin, c->nth, c->rm);
            c->kg.RM = c->rm;
        }
    }
    if (c->cells)
        build_cells(c, V, threads);
    if (c->band)
        build_band(c, V, threads);
    if (c->rows || c->sruns)
        return;
    if (c->win) {
        build_window_min(c, V, threads);
        c->kg.W = c->win;
    }
}

/* A thread's scratch doubles (a0, q0, q1 and the costs): a whole number
 * of cache lines and a spare one, so that no two threads' stores share a
 * line, and every row array starts on one (nwp is a multiple of 16) */
static size_t dp_sstride(const dp_ctx *c)
{
    return (3u * (size_t)c->nwp + (size_t)c->nu + 7u) / 8u * 8u + 8u;
}

/* malloc's, 64-byte aligned: the vector kernels' whole-vector loads and
 * stores of the rows' arrays (the dtheta3 nodes, the node states, the
 * batches, the controls' tau3) then each touch one cache line */
static void *dp_alloc64(size_t n)
{
    void *p = NULL;
    return posix_memalign(&p, 64, n ? n : 64) == 0 ? p : NULL;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The context's axes, steps, stage length and terminal tolerance from p
 * (jdt_solve's). */
static void ctx_axes(dp_ctx *c, const jdt_problem *p)
{
    c->p = p;
    c->ath = &p->grid.theta3;
    c->aw = &p->grid.dtheta3;
    c->au = &p->grid.tau3;
    c->hth = axis_step(c->ath);
    c->hw = axis_step(c->aw);
    c->hu = axis_step(c->au);
    c->nth = c->ath->n;
    c->nw = c->aw->n;
    c->nu = c->au->n;
    c->dt = p->path.duration / (double)(p->grid.stages - 1);
    c->half_dt2 = 0.5 * c->dt * c->dt;
    c->idt = 1.0 / c->dt;
    c->ihalf_dt2 = 1.0 / c->half_dt2;
    c->tol = problem_terminal_tol(p);
}

/* The kernels' grid (c->kg) from the axes, with tau (nu doubles) filled
 * with the controls as node_cost takes them. */
static void ctx_grid(dp_ctx *c, double *tau)
{
    int32_t u;
    for (u = 0; u < c->nu; u++)
        tau[u] = c->au->min + (double)u * c->hu;
    c->kg.tau = tau;
    c->kg.thmin = c->ath->min;
    c->kg.thmax = c->ath->max;
    c->kg.wmin = c->aw->min;
    c->kg.wmax = c->aw->max;
    c->kg.ihth = 1.0 / c->hth;
    c->kg.ihw = 1.0 / c->hw;
    c->kg.dt = c->dt;
    c->kg.half_dt2 = c->half_dt2;
    c->kg.nth = c->nth;
    c->kg.nw = c->nw;
    c->kg.interp = c->p->interp;
    c->kg.ihu = 1.0 / c->hu;
    c->kg.idt = c->idt;
    c->kg.ihalf_dt2 = c->ihalf_dt2;
    c->kg.nu = c->nu;
    c->kg.hu = c->hu;
}

int dp_node_fast_on(const jdt_problem *p, const double *V, const double *bmin, double vmin,
                    const unsigned char *feas, const kern_node *nd, int mode, double *best,
                    int32_t *arg)
{
    dp_ctx c;
    double *tau, *cost;
    memset(&c, 0, sizeof c);
    ctx_axes(&c, p);
    tau = dp_alloc64((size_t)c.nu * sizeof *tau);
    cost = malloc((size_t)c.nu * sizeof *cost);
    if (!tau || !cost) {
        free(tau);
        free(cost);
        return JDT_E_NOMEM;
    }
    ctx_grid(&c, tau);
    c.kg.isa = KERN_ISA_PORTABLE;
    c.fast = 1;
    c.bound = 1;
    c.bmin = (double *)(uintptr_t)bmin; /* only read here */
    c.nbth = (c.nth + DP_BLOCK - 1) / DP_BLOCK;
    c.nbw = (c.nw + DP_BLOCK - 1) / DP_BLOCK;
    c.vmin = vmin;
    c.term_feas = feas;
    *best = INFINITY;
    *arg = -1;
    if (mode == 0) {
        node_fast(&c, V, nd, cost, best, arg);
    } else if (mode == 1) {
        node_scan(&c, V, nd, 0, c.nu - 1, 0, best, arg);
    } else {
        /* into the last stage: dp_row's fast path (the terminal span), or
         * every control */
        int32_t lo = 0, hi = c.nu - 1;
        if (mode == 2)
            terminal_span(&c, nd, &lo, &hi);
        node_scan(&c, V, nd, lo, hi, 1, best, arg);
    }
    free(tau);
    free(cost);
    return JDT_OK;
}

int jdt_solve(const jdt_problem *p, const char *path,
              const jdt_solve_options *opt, double *cost0, jdt_error *err)
{
    jdt_solve_options o;
    dp_ctx c;
    pf_writer *w = NULL;
    double *Vnext = NULL, *Vcur = NULL, *tau = NULL, *wnode = NULL, *thcs = NULL;
    double *rwork = NULL;
    unsigned char *prepw = NULL;
    double *scratch = NULL;
    dp_scratch *sc = NULL;
    unsigned char *feas = NULL;
    size_t nodes, vbytes, bbytes, wbytes, cbytes, rbytes, bper, mbytes = 0;
    unsigned char *batch = NULL;
    void *map = NULL;
    double last_ck;
    int32_t N, k, kstart;
    int rc, threads, vmap = 0, pending;

    if ((rc = jdt_problem_validate(p, err)))
        return rc;
    if (!path)
        return err_set(err, JDT_E_NULL, "output path is NULL");
    if (opt)
        o = *opt;
    else
        jdt_solve_options_init(&o);
    if (o.method != JDT_SOLVE_FAST && o.method != JDT_SOLVE_REFERENCE)
        return err_set(err, JDT_E_ARGUMENT,
                       "options.method = %d: must be JDT_SOLVE_FAST (0) or "
                       "JDT_SOLVE_REFERENCE (1)",
                       o.method);
    if (isnan(o.checkpoint_s))
        return err_set(err, JDT_E_ARGUMENT,
                       "options.checkpoint_s = %.17g: must be a number of "
                       "seconds (< 0: never)",
                       o.checkpoint_s);
    if (o.resume != 0 && o.resume != 1)
        return err_set(err, JDT_E_ARGUMENT,
                       "options.resume = %d: must be 0 or 1", o.resume);
    if (o.resumed_from)
        *o.resumed_from = -1;
    if (o.threads < 0 || o.threads > 4096)
        return err_set(err, JDT_E_THREADS,
                       "threads = %d: must be 0 (default) or 1..4096",
                       o.threads);
    threads = o.threads;
#ifdef JDT_HAVE_OPENMP
    if (threads == 0)
        threads = omp_get_max_threads();
#else
    threads = 1;
#endif
    (void)threads;

    memset(&c, 0, sizeof c);
    task_ctx_init(&c.task, p);
    ctx_axes(&c, p);
    N = p->grid.stages;
    c.fast = o.method == JDT_SOLVE_FAST;
    c.kg.isa = kern_isa();
    {
        /* JDT_KERNEL=portable forces the portable kernel (tests run the
         * fast path both ways); read once, before any thread starts */
        const char *e = getenv("JDT_KERNEL");
        if (e && (strcmp(e, "portable") == 0 || strcmp(e, "blocks") == 0))
            c.kg.isa = KERN_ISA_PORTABLE;
        /* JDT_KERNEL=avx2: the eight-lane kernels on AVX2 (kernel_avx2.c)
         * where the CPU has AVX-512 too (tests and the benchmark) */
        if (e && strcmp(e, "avx2") == 0 && kern_isa_runs(KERN_ISA_AVX2))
            c.kg.isa = KERN_ISA_AVX2;
        /* JDT_KERNEL=avx512 (the gathers by VGATHER) or avx512sg (by
         * loads, kernel_avx512sg.c): either build where the CPU has
         * AVX-512, whichever kern_isa() takes */
        if (e && strcmp(e, "avx512") == 0 && kern_isa_runs(KERN_ISA_AVX512))
            c.kg.isa = KERN_ISA_AVX512;
        if (e && strcmp(e, "avx512sg") == 0 && kern_isa_runs(KERN_ISA_AVX512SG))
            c.kg.isa = KERN_ISA_AVX512SG;
    }
    c.bound = c.fast && !kern_isa_lanes8(c.kg.isa);
    /* With AVX-512 the default is kern_rows_scan (a lane a node) with its
     * run search or the band bound or both (below); JDT_PRUNE=0 drops
     * every bound.  JDT_KERNEL=nodes takes the node-by-node chunk kernel
     * instead (an earlier default, kept for
     * tests and the benchmark), whose chunk pruning is on for bilinear and
     * off for nearest (its chunks cost less than the bound there; README
     * "Speed"); JDT_PRUNE=0/1 switches it.  Read once, before any thread
     * starts. */
    {
        const char *e = getenv("JDT_PRUNE");
        const char *k = getenv("JDT_KERNEL");
        const int want = e && strcmp(e, "1") == 0 ? 1
                         : e && strcmp(e, "0") == 0 ? 0
                                                    : p->interp == JDT_INTERP_BILINEAR;
        const int nobound = e && strcmp(e, "0") == 0;
        const int only_runs = k && strcmp(k, "runs") == 0;
        const int force = only_runs || (k && strcmp(k, "both") == 0);
        double share;
        c.rows = c.fast && kern_isa_lanes8(c.kg.isa) &&
                 !(k && strcmp(k, "nodes") == 0);
        /* the run search in the rows it takes: where it takes nearly
         * all (of a sample), without the band bound, else over the band
         * bound's survivors, and not at all where it takes few.
         * JDT_KERNEL=band leaves the run search out, JDT_KERNEL=runs the
         * band bound, JDT_KERNEL=both keeps both. */
        share = c.rows && !nobound ? runs_share(&c) : 0.0;
        c.kg.runs = c.rows && !nobound && !(k && strcmp(k, "band") == 0) &&
                    (force || share >= 0.1);
        /* elsewhere the run search in scalar C (runs.c), with node_fast's
         * block bound for the rows and nodes it does not take;
         * JDT_KERNEL=blocks leaves it out */
        c.sruns = c.fast && c.kg.isa == KERN_ISA_PORTABLE && !nobound &&
                  !(k && strcmp(k, "blocks") == 0);
        c.cells = (c.kg.runs || c.sruns) && p->interp == JDT_INTERP_BILINEAR;
        c.band = (c.rows || c.sruns) && !nobound &&
                 !(c.kg.runs && (only_runs || (!force && share >= 0.9)));
        /* the run search alone: the rows it does not take are bounded by
         * the stage's minimum */
        c.kg.vlow = c.kg.runs && !c.band;
        c.prune = !c.rows && want && c.fast && kern_isa_lanes8(c.kg.isa) &&
                  c.nth >= KERN_WIN(p->interp) && c.nw >= KERN_WIN(p->interp);
    }
    c.nbth = (c.nth + DP_BLOCK - 1) / DP_BLOCK;
    c.nbw = (c.nw + DP_BLOCK - 1) / DP_BLOCK;
    nodes = (size_t)c.nth * (size_t)c.nw;

    vbytes = 2 * nodes * sizeof *Vnext;
    bbytes = c.bound ? (size_t)c.nbth * (size_t)c.nbw * sizeof *c.bmin : 0;
    wbytes = c.prune ? nodes * sizeof *c.win : c.band ? 2 * nodes * sizeof *c.win : 0;
    cbytes = c.cells ? nodes * sizeof *c.cmin : 0;
    /* the run search alone: the row minima and their windows (kg.RM) for
     * its first cut, by default in nearest mode (in bilinear mode they
     * cost more than they save: README "Speed"); JDT_RUNS_RM=0/1 leaves
     * them out or takes them (the first cut then takes V_{k+1}'s
     * minimum; the bytes do not depend on it) */
    {
        const char *e = getenv("JDT_RUNS_RM");
        const int want = e && strcmp(e, "1") == 0   ? 1
                         : e && strcmp(e, "0") == 0 ? 0
                                                    : p->interp == JDT_INTERP_NEAREST;
        c.rm_on = c.kg.vlow && want;
    }
    rbytes = c.rm_on ? (size_t)(KERN_RM_TOP + 2) * (size_t)c.nth * sizeof(double) : 0;
    {
        /* the tables and the two slabs go to the scratch mapping once
         * they reach PF_SCRATCH_MIN together, so that anonymous memory
         * stays under 64 MiB whatever the grid; JDT_SCRATCH_MIN=BYTES
         * moves the threshold (tests) */
        const char *e = getenv("JDT_SCRATCH_MIN");
        size_t lim = PF_SCRATCH_MIN;
        if (e && *e) {
            char *end;
            const unsigned long long v = strtoull(e, &end, 10);
            if (*end == '\0')
                lim = (size_t)v;
        }
        vmap = vbytes + bbytes + wbytes + cbytes + rbytes + 4 * nodes >= lim;
    }
    if (!vmap) {
        Vnext = malloc(nodes * sizeof *Vnext);
        Vcur = malloc(nodes * sizeof *Vcur);
    } /* else mapped from a scratch file once the writer exists */
    feas = malloc((size_t)c.nth);
    if (!vmap && c.bound)
        c.bmin = malloc(bbytes);
    if (!vmap && (c.prune || c.band))
        c.win = malloc(wbytes);
    if (!vmap && c.cells)
        c.cmin = malloc(cbytes);
    if (!vmap && rbytes)
        c.rowmin = malloc(rbytes);
    if (c.band)
        c.bandtmp = malloc((size_t)threads * (size_t)(c.nw + KERN_BAND_COLS) * sizeof *c.bandtmp);
    tau = dp_alloc64((size_t)c.nu * sizeof *tau);
    /* the row arrays padded to a multiple of 16 nodes (nwp), so that
     * kern_states and kern_intervals run whole vectors (16 int32 lanes
     * for the intervals) without a scalar tail; the padding's nodes
     * repeat the last dtheta3 and are never read */
    c.nwp = (c.nw + 15) & ~(int32_t)15;
    wnode = dp_alloc64((size_t)c.nwp * sizeof *wnode);
    thcs = malloc(2 * (size_t)c.nth * sizeof *thcs);
    sc = malloc((size_t)threads * sizeof *sc);
    scratch = dp_alloc64((size_t)threads * dp_sstride(&c) * sizeof *scratch);
    /* a thread's batch: work (16 doubles), best, a node; then lo, hi, idx,
     * arg and mask (4 bytes each), per dtheta3 node */
    bper = (size_t)c.nwp * (17u * sizeof(double) + sizeof(kern_node) +
                           5u * sizeof(int32_t) + sizeof(uint32_t));
    bper = (bper + 63u) / 64u * 64u; /* blocks a multiple of 64 bytes apart */
    if (c.prune || c.rows || c.sruns)
        batch = dp_alloc64((size_t)threads * bper);
    if (c.sruns)
        prepw = malloc((size_t)threads * (size_t)c.nwp * KERN_RUNS_PREP);
    if (c.rows)
        rwork = malloc((size_t)threads * KERN_RWORK * sizeof *rwork);
    if ((!vmap && (!Vnext || !Vcur || (c.bound && !c.bmin) ||
                   ((c.prune || c.band) && !c.win) || (c.cells && !c.cmin) ||
                   (rbytes && !c.rowmin))) ||
        !feas ||
        !tau || !wnode || !thcs || (c.band && !c.bandtmp) ||
        !sc || !scratch || ((c.prune || c.rows || c.sruns) && !batch) || (c.rows && !rwork) ||
        (c.sruns && !prepw)) {
        rc = err_set(err, JDT_E_NOMEM,
                     "cannot allocate 2 x %zu cost-to-go values and the "
                     "solver's tables",
                     nodes);
        goto out;
    }
    c.term_feas = feas;
    {
        int32_t j;
        int t;
        for (j = 0; j < c.nw; j++)
            wnode[j] = axis_node(c.aw, c.hw, j);
        for (; j < c.nwp; j++)
            wnode[j] = wnode[c.nw - 1];
        for (j = 0; j < c.nth; j++) {
            /* as task_row_eval takes them */
            const double th = axis_node(c.ath, c.hth, j);
            thcs[j] = cos(th);
            thcs[c.nth + j] = sin(th);
        }
        c.c3n = thcs;
        c.s3n = thcs + c.nth;
        for (t = 0; t < threads; t++) {
            double *b = scratch + (size_t)t * dp_sstride(&c);
            sc[t].a0 = b;
            sc[t].q0 = b + c.nwp;
            sc[t].q1 = b + 2 * (size_t)c.nwp;
            sc[t].cost = b + 3 * (size_t)c.nwp;
            sc[t].rwork = rwork ? rwork + (size_t)t * KERN_RWORK : NULL;
            sc[t].prep = prepw ? prepw + (size_t)t * (size_t)c.nwp * KERN_RUNS_PREP : NULL;
            if (c.prune || c.rows || c.sruns) {
                unsigned char *q = batch + (size_t)t * bper;
                const size_t nw = (size_t)c.nwp;
                sc[t].work = (double *)(void *)q;
                sc[t].best = sc[t].work + 16 * nw;
                sc[t].nodes = (kern_node *)(void *)(sc[t].best + nw);
                sc[t].lo = (int32_t *)(void *)(sc[t].nodes + nw);
                sc[t].hi = sc[t].lo + nw;
                sc[t].idx = sc[t].hi + nw;
                sc[t].arg = sc[t].idx + nw;
                sc[t].mask = (uint32_t *)(void *)(sc[t].arg + nw);
                sc[t].kind = (int32_t *)(void *)(sc[t].mask + nw);
            }
        }
        c.wnode = wnode;
        ctx_grid(&c, tau);
        {
            /* a band's rows: those the successors of about twelve dtheta3
             * columns of controls cross (theta' moves dt / 2 for each unit
             * of w'), plus the lookup's own; JDT_BAND_ROWS=N sets it */
            const char *e = getenv("JDT_BAND_ROWS");
            const int set = e ? atoi(e) : 0;
            const double cross = ceil(12.0 * c.hw * (0.5 * c.dt) / c.hth);
            c.kg.brows = set > 0 && set <= 64
                             ? set
                             : KERN_BAND_ROWS(p->interp) +
                                   (int32_t)(cross < 30.0 ? cross : 30.0);
        }
        c.kg.W = NULL;
        c.kg.B = c.kg.Bn = NULL;
        c.kg.C = NULL;
        c.kg.RM = NULL;
        c.kg.Vmin = INFINITY;
    }
    if ((rc = pf_create(path, p, &w, err)))
        goto out;
    if (vmap) {
        /* large grids: the two cost-to-go stages, the pruning table and the
         * stage slab live in file-backed pages, so anonymous memory stays
         * small whatever the grid */
        const size_t sbytes = (nodes * 4u + 63u) / 64u * 64u; /* 2 slabs */
        mbytes = vbytes + sbytes + bbytes + wbytes + cbytes + rbytes;
        map = pf_scratch_map(w, mbytes, err, &rc);
        if (!map)
            goto out;
        Vnext = (double *)map;
        Vcur = Vnext + nodes;
        pf_use_slab(w, (int16_t *)(void *)((unsigned char *)map + vbytes));
        if (c.bound)
            c.bmin = (double *)(void *)((unsigned char *)map + vbytes + sbytes);
        if (c.prune || c.band)
            c.win = (double *)(void *)((unsigned char *)map + vbytes + sbytes +
                                       bbytes);
        if (c.cells)
            c.cmin = (double *)(void *)((unsigned char *)map + vbytes + sbytes +
                                        bbytes + wbytes);
        if (rbytes)
            c.rowmin = (double *)(void *)((unsigned char *)map + vbytes + sbytes +
                                          bbytes + wbytes + cbytes);
    }
    c.rm = c.rowmin ? c.rowmin + c.nth : NULL;

    /* stage N-1 feasibility per theta node: the terminal set of stage N-2 */
    {
        const double tN = p->path.duration;
        int32_t i;
        for (i = 0; i < c.nth; i++) {
            task_row r;
            feas[i] = (unsigned char)task_row_eval(
                &c.task, tN, axis_node(c.ath, c.hth, i), &r);
        }
    }
    kstart = N - 1;
    if (o.resume) {
        int16_t *buf = pf_stage_begin(w, N - 1, err, &rc);
        int32_t kr;
        if (!buf)
            goto out;
        if (pf_resume(w, Vnext, buf, &kr)) {
            kstart = kr - 1;
            if (o.resumed_from)
                *o.resumed_from = kr;
            if (kstart < N - 2)
                build_bounds(&c, Vnext, threads, NULL);
        }
    }
    last_ck = now_s();

    /* Stage k + 1's slab goes to the file (pending) while stage k is
     * computed into the other slab: one thread writes it, then joins the
     * rows (dynamic schedule). */
    pending = 0;
    for (k = kstart; k >= 0; k--) {
        int16_t *slab = pf_stage_begin(w, k, err, &rc);
        long nfeas = 0;
        double vmin = INFINITY;
        int wrc = JDT_OK;
        jdt_error werr;
        task_at at; /* the path's point at t_k, shared by the rows */
        int32_t i;
        const int32_t share = c.nth / (4 * threads);
        const int chunk = share < 1 ? 1 : share > DP_CHUNK ? DP_CHUNK : (int)share;
        (void)chunk; /* without OpenMP */
        if (!slab)
            goto out;
        task_at_eval(&c.task, p->path.duration * (double)k / (double)(N - 1), &at);
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel num_threads(threads)
#endif
        {
#ifdef JDT_HAVE_OPENMP
#pragma omp single nowait
#endif
            if (pending)
                wrc = pf_stage_end(w, k + 1, &werr);
#ifdef JDT_HAVE_OPENMP
#pragma omp for schedule(dynamic, chunk) reduction(+ : nfeas) reduction(min : vmin)
#endif
            for (i = 0; i < c.nth; i++) {
                const size_t off = (size_t)i * (size_t)c.nw;
#ifdef JDT_HAVE_OPENMP
                const dp_scratch *mine = &sc[omp_get_thread_num()];
#else
                const dp_scratch *mine = &sc[0];
#endif
                double rmin = NAN; /* dp_row may know the row's least */
                nfeas += dp_row(&c, k, &at, i, Vnext, Vcur + off, slab + off, mine, &rmin);
                if (c.kg.vlow) {
                    /* the stage's minimum, and the row's (kg.RM), from
                     * the row while it is hot */
                    const double r = isnan(rmin) ? kern_min(&c.kg, Vcur + off, c.nw) : rmin;
                    vmin = r < vmin ? r : vmin;
                    if (c.rm_on)
                        c.rowmin[i] = r;
                }
            }
        }
        if (pending && wrc) {
            if (err)
                *err = werr;
            rc = wrc;
            goto out;
        }
        pending = 1;
        if (nfeas == 0) {
            rc = err_set(err, JDT_E_UNREACHABLE,
                         "no theta3 node of the grid is feasible at stage %ld "
                         "(t = %.17g s): the path leaves the workspace the "
                         "grid covers",
                         (long)k,
                         p->path.duration * (double)k / (double)(N - 1));
            goto out;
        }
        {
            double *tmp = Vnext;
            Vnext = Vcur;
            Vcur = tmp;
        }
        if (k > 0 && k - 1 < N - 2)
            build_bounds(&c, Vnext, threads, &vmin);
        if (o.progress && o.progress(o.userdata, N - k, N)) {
            /* resumable: stage k's slab written, a last checkpoint, then
             * keep both files */
            jdt_error e2;
            const int keep = o.resume && k > 0 &&
                             pf_stage_end(w, k, &e2) == JDT_OK &&
                             pf_checkpoint(w, k, Vnext, &e2) == JDT_OK;
            rc = err_set(err, JDT_E_CANCELLED,
                         "solve cancelled by the progress callback after %ld of "
                         "%ld stages%s",
                         (long)(N - k), (long)N,
                         keep ? " (resumable: partial file and checkpoint kept)"
                              : "");
            if (keep) {
                pf_abort_keep(w, 1);
                w = NULL;
            }
            goto out;
        }
        if (k > 0 && o.checkpoint_s >= 0.0 &&
            now_s() - last_ck >= o.checkpoint_s) {
            /* the checkpoint counts stage k: its slab goes first */
            pending = 0;
            if ((rc = pf_stage_end(w, k, err)) ||
                (rc = pf_checkpoint(w, k, Vnext, err)))
                goto out;
            last_ck = now_s();
        }
    }
    if (pending && (rc = pf_stage_end(w, 0, err)))
        goto out;
    /* Vnext now holds V_0 */
    {
        const double v0 = lookup_cost(Vnext, c.ath, c.hth, c.aw, c.hw,
                                      p->interp, p->start_theta3,
                                      p->start_dtheta3);
        if (!(v0 < INFINITY)) {
            rc = err_set(err, JDT_E_NO_SOLUTION,
                         "no admissible motion from the start (theta3, "
                         "dtheta3) = (%.17g, %.17g) reaches |dtheta3(T)| <= "
                         "%.17g within the bounds",
                         p->start_theta3, p->start_dtheta3, c.tol);
            goto out;
        }
        rc = pf_commit(w, Vnext, v0, err);
        w = NULL;
        if (rc == JDT_OK && cost0)
            *cost0 = v0;
    }
out:
    if (w)
        pf_abort(w);
    if (vmap) {
        pf_scratch_unmap(map, mbytes);
    } else {
        free(Vnext);
        free(Vcur);
        free(c.bmin);
        free(c.win);
        free(c.cmin);
        free(c.rowmin);
    }
    free(feas);
    free(tau);
    free(wnode);
    free(thcs);
    free(sc);
    free(scratch);
    free(c.bandtmp);
    free(batch);
    free(rwork);
    free(prepw);
    return rc;
}
