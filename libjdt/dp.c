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
 *    policy file as soon as it is done.
 */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

#ifdef JDT_HAVE_OPENMP
#include <omp.h>
#endif

void jdt_solve_options_init(jdt_solve_options *o)
{
    if (o) {
        o->threads = 0;
        o->progress = NULL;
        o->userdata = NULL;
    }
}

typedef struct dp_ctx {
    const jdt_problem *p;
    task_ctx task;
    const jdt_axis *ath, *aw, *au;
    double hth, hw, hu, dt, tol;
    int32_t nth, nw, nu;
    const unsigned char *term_feas; /* stage N-1 feasibility per theta node */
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

/* One theta row of stage k: fills V[j] and ctrl[j] for all dtheta3 nodes.
 * Returns 1 if the row's state is feasible. */
static int dp_row(const dp_ctx *c, int32_t k, int32_t i, const double *Vnext,
                  double *V, int16_t *ctrl)
{
    const jdt_problem *p = c->p;
    const int32_t N = p->grid.stages;
    const double t = p->path.duration * (double)k / (double)(N - 1);
    const double th = axis_node(c->ath, c->hth, i);
    const double dt = c->dt, half_dt2 = 0.5 * dt * dt;
    const double thmin = c->ath->min, thmax = c->ath->max;
    const double wmin = c->aw->min, wmax = c->aw->max;
    const int last = (k == N - 1), to_terminal = (k == N - 2);
    task_row r;
    int32_t j, u;

    if (!task_row_eval(&c->task, t, th, &r)) {
        for (j = 0; j < c->nw; j++) {
            V[j] = INFINITY;
            ctrl[j] = -1;
        }
        return 0;
    }
    for (j = 0; j < c->nw; j++) {
        const double w = axis_node(c->aw, c->hw, j);
        task_state s;
        double q[3], best = INFINITY, inv_a1;
        int32_t arg = -1;
        task_state_eval(&c->task, &r, w, &s);
        criterion_quad(p->criterion, &r, &s, q);
        inv_a1 = 1.0 / r.a1;
        for (u = 0; u < c->nu; u++) {
            const double tau3 = c->au->min + (double)u * c->hu;
            const double alpha = control_alpha(tau3, s.a0, inv_a1);
            const double P = q[0] + alpha * (q[1] + alpha * q[2]);
            double cost;
            if (last) {
                cost = P;
            } else {
                double th2, w2;
                step_state(th, w, alpha, dt, half_dt2, &th2, &w2);
                if (!(th2 >= thmin && th2 <= thmax && w2 >= wmin && w2 <= wmax))
                    continue;
                cost = dt * P +
                       (to_terminal ? terminal_cost(c, th2, w2)
                                    : lookup_cost(Vnext, c->ath, c->hth, c->aw,
                                                  c->hw, p->interp, th2, w2));
            }
            if (cost < best) {
                best = cost;
                arg = u;
            }
        }
        V[j] = last ? (fabs(w) <= c->tol ? 0.0 : INFINITY) : best;
        ctrl[j] = (int16_t)arg;
    }
    return 1;
}

int jdt_solve(const jdt_problem *p, const char *path,
              const jdt_solve_options *opt, double *cost0, jdt_error *err)
{
    jdt_solve_options o;
    dp_ctx c;
    pf_writer *w = NULL;
    double *Vnext = NULL, *Vcur = NULL;
    unsigned char *feas = NULL;
    size_t nodes;
    int32_t N, k;
    int rc, threads;

    if ((rc = jdt_problem_validate(p, err)))
        return rc;
    if (!path)
        return err_set(err, JDT_E_NULL, "output path is NULL");
    if (opt)
        o = *opt;
    else
        jdt_solve_options_init(&o);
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
    c.p = p;
    task_ctx_init(&c.task, p);
    c.ath = &p->grid.theta3;
    c.aw = &p->grid.dtheta3;
    c.au = &p->grid.tau3;
    c.hth = axis_step(c.ath);
    c.hw = axis_step(c.aw);
    c.hu = axis_step(c.au);
    c.nth = c.ath->n;
    c.nw = c.aw->n;
    c.nu = c.au->n;
    N = p->grid.stages;
    c.dt = p->path.duration / (double)(N - 1);
    c.tol = problem_terminal_tol(p);
    nodes = (size_t)c.nth * (size_t)c.nw;

    Vnext = malloc(nodes * sizeof *Vnext);
    Vcur = malloc(nodes * sizeof *Vcur);
    feas = malloc((size_t)c.nth);
    if (!Vnext || !Vcur || !feas) {
        rc = err_set(err, JDT_E_NOMEM,
                     "cannot allocate 2 x %zu cost-to-go values", nodes);
        goto out;
    }
    c.term_feas = feas;
    if ((rc = pf_create(path, p, &w, err)))
        goto out;

    for (k = N - 1; k >= 0; k--) {
        int16_t *slab = pf_stage_begin(w, k, err, &rc);
        long nfeas = 0;
        int32_t i;
        if (!slab)
            goto out;
#ifdef JDT_HAVE_OPENMP
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) reduction(+ : nfeas)
#endif
        for (i = 0; i < c.nth; i++) {
            const size_t off = (size_t)i * (size_t)c.nw;
            const int f = dp_row(&c, k, i, Vnext, Vcur + off, slab + off);
            if (k == N - 1)
                feas[i] = (unsigned char)f;
            nfeas += f;
        }
        if ((rc = pf_stage_end(w, k, err)))
            goto out;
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
        if (o.progress && o.progress(o.userdata, N - k, N)) {
            rc = err_set(err, JDT_E_CANCELLED,
                         "solve cancelled by the progress callback after %ld of "
                         "%ld stages",
                         (long)(N - k), (long)N);
            goto out;
        }
    }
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
    free(Vnext);
    free(Vcur);
    free(feas);
    return rc;
}
