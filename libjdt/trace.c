/*
 * trace.c - follow a stored policy forward from an initial state.
 *
 * The state is propagated continuously with step_state(), the solver's
 * integrator; the control is read from the policy (nearest node, or tau3
 * interpolated bilinearly for bilinear-mode policies), except at the last
 * transition, whose cost-to-go is known in closed form: there the Bellman
 * minimum is evaluated exactly at the continuous state, so the motion ends
 * inside the terminal set whatever the lookup mode.
 */
#include "internal.h"

/* tau3 to apply at stage k from state (th, w); returns 0 if none. */
static int policy_tau3(const jdt_policy *pol, int32_t k, double th, double w,
                       double *tau3)
{
    const jdt_grid *g = &pol->problem.grid;
    const double hth = axis_step(&g->theta3), hw = axis_step(&g->dtheta3);
    const double hu = axis_step(&g->tau3);
    const size_t nw = (size_t)g->dtheta3.n;
    const int16_t *slab = pol->controls + (size_t)k * pol->slab_elems;
    int32_t i, j;
    if (pol->problem.interp == JDT_INTERP_BILINEAR) {
        double fx, fy, wt[4], acc = 0.0;
        int16_t c[4];
        int q, ok = 1;
        i = axis_cell(&g->theta3, hth, th, &fx);
        j = axis_cell(&g->dtheta3, hw, w, &fy);
        c[0] = slab[(size_t)i * nw + (size_t)j];
        c[1] = slab[(size_t)i * nw + (size_t)j + 1];
        c[2] = slab[(size_t)(i + 1) * nw + (size_t)j];
        c[3] = slab[(size_t)(i + 1) * nw + (size_t)j + 1];
        wt[0] = (1.0 - fx) * (1.0 - fy);
        wt[1] = (1.0 - fx) * fy;
        wt[2] = fx * (1.0 - fy);
        wt[3] = fx * fy;
        for (q = 0; q < 4; q++) {
            if (wt[q] > 0.0) {
                if (c[q] < 0 || c[q] >= g->tau3.n)
                    ok = 0;
                else
                    acc += wt[q] * (g->tau3.min + (double)c[q] * hu);
            }
        }
        if (ok) {
            *tau3 = acc;
            return 1;
        }
    }
    i = axis_nearest(&g->theta3, hth, th);
    j = axis_nearest(&g->dtheta3, hw, w);
    {
        const int16_t c = slab[(size_t)i * nw + (size_t)j];
        if (c < 0 || c >= g->tau3.n)
            return 0;
        *tau3 = g->tau3.min + (double)c * hu;
    }
    return 1;
}

typedef struct final_feas {
    const task_ctx *task;
    const jdt_problem *p;
    double hth, t;
} final_feas;

static int feas_direct(const void *ud, int32_t i)
{
    const final_feas *f = (const final_feas *)ud;
    task_row r;
    return task_row_eval(f->task, f->t, axis_node(&f->p->grid.theta3, f->hth, i),
                         &r);
}

/* The last transition's cost-to-go V_{N-1} is known in closed form (0 on
 * the terminal set, +inf elsewhere), so the Bellman minimum is evaluated
 * exactly at the continuous state instead of at a node.  Returns 0 if no
 * control reaches the terminal set. */
static int final_tau3(const task_ctx *c, const jdt_problem *p,
                      const task_row *r, const task_state *st, double th,
                      double w, double *tau3)
{
    const jdt_grid *g = &p->grid;
    const int32_t N = g->stages;
    const double dt = p->path.duration / (double)(N - 1), half_dt2 = 0.5 * dt * dt;
    const double hu = axis_step(&g->tau3), inv_a1 = 1.0 / r->a1;
    const double tol = problem_terminal_tol(p);
    final_feas f;
    double q[3], best = INFINITY;
    int32_t u;
    f.task = c;
    f.p = p;
    f.hth = axis_step(&g->theta3);
    f.t = p->path.duration;
    criterion_quad(p->criterion, r, st, q);
    for (u = 0; u < g->tau3.n; u++) {
        const double v = g->tau3.min + (double)u * hu;
        const double alpha = control_alpha(v, st->a0, inv_a1);
        double th2, w2, P;
        step_state(th, w, alpha, dt, half_dt2, &th2, &w2);
        if (!(th2 >= g->theta3.min && th2 <= g->theta3.max &&
              w2 >= g->dtheta3.min && w2 <= g->dtheta3.max))
            continue;
        if (!terminal_ok(p, f.hth, tol, th2, w2, feas_direct, &f))
            continue;
        P = q[0] + alpha * (q[1] + alpha * q[2]);
        if (P < best) {
            best = P;
            *tau3 = v;
        }
    }
    return best < INFINITY;
}

/* tau3 at stage k from (th, w): the exact minimum into the terminal set at
 * stage N-2, the policy's lookup elsewhere; 0 if there is none. */
static int stage_tau3(const jdt_policy *pol, int32_t k, const task_row *r,
                      const task_state *st, double th, double w, double *tau3)
{
    const jdt_problem *p = &pol->problem;
    if (k == p->grid.stages - 2 && final_tau3(&pol->task, p, r, st, th, w, tau3))
        return 1;
    return policy_tau3(pol, k, th, w, tau3);
}

/* The motion and torques of control alpha at a row and state. */
static void motion_of(const task_row *r, const task_state *st, double alpha,
                      double theta[3], double dtheta[3], double ddtheta[3],
                      double tau[3], double tau_d[3])
{
    int q;
    for (q = 0; q < 3; q++) {
        const double f = q < 2 ? r->f[q] : 1.0;
        theta[q] = r->theta[q];
        dtheta[q] = st->dtheta[q];
        ddtheta[q] = st->ddtheta0[q] + f * alpha;
        tau[q] = st->tau0[q] + r->tau1[q] * alpha;
        tau_d[q] = st->taud0[q] + r->taud1[q] * alpha;
    }
}

/* Why a row is infeasible, for messages. */
static const char *row_reason(const task_row *r, const jdt_problem *p)
{
    return !r->ik ? "no inverse kinematics"
           : fabs(r->sin_psi) < p->sing_min ? "near-singular"
                                            : "|a1| < a1_min";
}

int jdt_trace(const jdt_policy *pol, double theta3, double dtheta3,
              jdt_trace_row *rows, size_t nrows, jdt_trace_summary *summary,
              jdt_error *err)
{
    const jdt_problem *p;
    const task_ctx *c;
    double dt, th = theta3, w = dtheta3;
    jdt_trace_summary s;
    int32_t N, k;
    int rc, q;

    if (!pol || !rows)
        return err_set(err, JDT_E_NULL, "%s is NULL", pol ? "rows" : "policy");
    p = &pol->problem;
    N = p->grid.stages;
    if (nrows < (size_t)N)
        return err_set(err, JDT_E_ARGUMENT,
                       "nrows = %zu: the policy has %ld stages", nrows,
                       (long)N);
    if ((rc = jdt_policy_cost0(pol, theta3, dtheta3, &s.dp_cost, err)))
        return rc;

    c = &pol->task;
    dt = p->path.duration / (double)(N - 1);
    s.traced_cost = s.int_P1 = s.int_P2 = 0.0;
    s.peak_P1 = s.peak_P2 = 0.0;
    s.max_abs_dtheta[0] = s.max_abs_dtheta[1] = s.max_abs_dtheta[2] = 0.0;

    for (k = 0; k < N; k++) {
        const double t = p->path.duration * (double)k / (double)(N - 1);
        jdt_trace_row *R = rows + k;
        task_row r;
        task_state st;
        double tau3 = 0.0, alpha;
        if (!task_row_eval(c, t, th, &r))
            return err_set(err, k == 0 ? JDT_E_START_INFEASIBLE : JDT_E_INFEASIBLE,
                           "stage %ld (t = %.17g s): theta3 = %.17g is "
                           "infeasible (%s)",
                           (long)k, t, th, row_reason(&r, p));
        if (k == 0 && !(s.dp_cost < INFINITY))
            return err_set(err, JDT_E_NO_SOLUTION,
                           "no admissible motion from (theta3, dtheta3) = "
                           "(%.17g, %.17g): its cost-to-go is +inf",
                           theta3, dtheta3);
        task_state_eval(c, &r, w, &st);
        if (!stage_tau3(pol, k, &r, &st, th, w, &tau3))
            return err_set(err, k == 0 ? JDT_E_START_INFEASIBLE : JDT_E_INFEASIBLE,
                           "stage %ld (t = %.17g s): the policy has no "
                           "admissible control at (theta3, dtheta3) = (%.17g, "
                           "%.17g)",
                           (long)k, t, th, w);
        alpha = control_alpha(tau3, st.a0, 1.0 / r.a1);
        R->t = t;
        R->P1 = R->P2 = 0.0;
        motion_of(&r, &st, alpha, R->theta, R->dtheta, R->ddtheta, R->tau,
                  R->tau_d);
        for (q = 0; q < 3; q++) {
            R->P1 += R->tau_d[q] * R->tau_d[q];
            R->P2 += R->tau[q] * R->tau[q];
            if (fabs(st.dtheta[q]) > s.max_abs_dtheta[q])
                s.max_abs_dtheta[q] = fabs(st.dtheta[q]);
        }
        R->tip[0] = c->arm.l[0] * r.cphi[0] + c->arm.l[1] * r.cphi[1] +
                    c->arm.l[2] * r.cphi[2];
        R->tip[1] = c->arm.l[0] * r.sphi[0] + c->arm.l[1] * r.sphi[1] +
                    c->arm.l[2] * r.sphi[2];
        if (R->P1 > s.peak_P1)
            s.peak_P1 = R->P1;
        if (R->P2 > s.peak_P2)
            s.peak_P2 = R->P2;
        if (k < N - 1) {
            s.int_P1 += dt * R->P1;
            s.int_P2 += dt * R->P2;
            step_state(th, w, alpha, dt, 0.5 * dt * dt, &th, &w);
            if (!(th >= p->grid.theta3.min && th <= p->grid.theta3.max &&
                  w >= p->grid.dtheta3.min && w <= p->grid.dtheta3.max))
                return err_set(err, JDT_E_INFEASIBLE,
                               "stage %ld (t = %.17g s): the motion left the "
                               "grid at (theta3, dtheta3) = (%.17g, %.17g)",
                               (long)(k + 1), p->path.duration * (double)(k + 1) /
                                                  (double)(N - 1),
                               th, w);
        }
    }
    if (!(fabs(w) <= problem_terminal_tol(p)))
        return err_set(err, JDT_E_INFEASIBLE,
                       "the motion ends with dtheta3 = %.17g, outside the "
                       "terminal set |dtheta3| <= %.17g",
                       w, problem_terminal_tol(p));
    s.traced_cost = p->criterion == JDT_CRITERION_P1 ? s.int_P1 : s.int_P2;
    if (summary)
        *summary = s;
    return JDT_OK;
}

int jdt_policy_query(const jdt_policy *pol, double t, double theta3,
                     double dtheta3, jdt_command *out, jdt_error *err)
{
    const jdt_problem *p;
    const jdt_grid *g;
    task_row r;
    task_state st;
    double dt, tau3 = 0.0, alpha;
    int32_t N, k;
    int rc;
    if (!pol || !out)
        return err_set(err, JDT_E_NULL, "%s is NULL", pol ? "out" : "policy");
    p = &pol->problem;
    g = &p->grid;
    if (!isfinite(t) || !isfinite(theta3) || !isfinite(dtheta3))
        return err_set(err, JDT_E_ARGUMENT,
                       "t = %.17g, theta3 = %.17g, dtheta3 = %.17g: must be "
                       "finite",
                       t, theta3, dtheta3);
    if (t < 0.0 || t > p->path.duration)
        return err_set(err, JDT_E_ARGUMENT,
                       "t = %.17g s: outside the motion [0, %.17g]", t,
                       p->path.duration);
    if ((rc = grid_check_state(g, theta3, dtheta3, err)))
        return rc;
    N = g->stages;
    dt = p->path.duration / (double)(N - 1);
    /* the stage whose interval holds t; a t within 1e-9 of a stage time
     * (rounding) belongs to that stage */
    k = (int32_t)(t / dt + 1e-9);
    if (k > N - 1)
        k = N - 1;
    if (!task_row_eval(&pol->task, t, theta3, &r))
        return err_set(err, JDT_E_INFEASIBLE,
                       "t = %.17g s: theta3 = %.17g is infeasible (%s)", t,
                       theta3, row_reason(&r, p));
    task_state_eval(&pol->task, &r, dtheta3, &st);
    if (!stage_tau3(pol, k, &r, &st, theta3, dtheta3, &tau3))
        return err_set(err, JDT_E_INFEASIBLE,
                       "stage %ld (t = %.17g s): the policy has no admissible "
                       "control at (theta3, dtheta3) = (%.17g, %.17g)",
                       (long)k, t, theta3, dtheta3);
    alpha = control_alpha(tau3, st.a0, 1.0 / r.a1);
    out->stage = k;
    out->tau3 = tau3;
    motion_of(&r, &st, alpha, out->theta, out->dtheta, out->ddtheta, out->tau,
              out->tau_d);
    return JDT_OK;
}
