/*
 * task.c - redundancy resolution with theta3 as the free joint.
 *
 * At (t, theta3) the tip must be at x(t): links 2 and 3 with theta3 fixed
 * form one virtual link rho e^{i beta} = l2 + l3 e^{i theta3}, so
 * (theta1, theta2) follow from two-link IK with lengths (l1, rho); the
 * virtual elbow psi = theta2 + beta keeps the sign `elbow`.  The dependent
 * Jacobian Jt = [J1 J2] has det = l1 rho sin(psi).
 *
 *   dtheta_{1,2}  = Jt^-1 (xd - J3 w3)              = v0 + f w3
 *   ddtheta_{1,2} = Jt^-1 (xdd - Jdot qd - J3 alpha) = g  + f alpha
 *
 * with f = -Jt^-1 J3.  Everything that does not depend on w3 lives in a
 * task_row, shared by all dtheta3 nodes of a stage.
 */
#include "internal.h"

void task_ctx_init(task_ctx *c, const jdt_problem *p)
{
    arm_coef_init(&c->arm, &p->robot);
    c->path = p->path;
    c->elbow = p->elbow;
    c->sing_min = p->sing_min;
    c->a1_min = p->a1_min;
}

static double wrap_pi(double a)
{
    /* to (-pi, pi] */
    const double two_pi = 6.283185307179586476925;
    if (a > 3.14159265358979323846 || a <= -3.14159265358979323846)
        a -= two_pi * ceil((a - 3.14159265358979323846) / two_pi);
    return a;
}

/* The virtual arm's elbow: the virtual link rho e^{i beta} = l2 + l3
 * e^{i theta3} (wx + i wy) from theta3's cosine and sine, and the elbow
 * angle psi's cosine and sine (sign elbow).  Returns 1 if the tip is in
 * reach. */
typedef struct ik_elbow {
    double wx, wy, rho, cpsi, spsi;
} ik_elbow;

static int ik_elbow_eval(const double l[3], const double tip[2], double c3,
                         double s3, int elbow, ik_elbow *e)
{
    const double wx = l[1] + l[2] * c3, wy = l[2] * s3;
    const double rho2 = wx * wx + wy * wy, rho = sqrt(rho2);
    const double r2 = tip[0] * tip[0] + tip[1] * tip[1];
    double cpsi;
    e->wx = wx;
    e->wy = wy;
    e->rho = rho;
    if (!(rho > 0.0))
        return 0;
    cpsi = (r2 - l[0] * l[0] - rho2) / (2.0 * l[0] * rho);
    if (!(cpsi >= -1.0 && cpsi <= 1.0))
        return 0;
    e->cpsi = cpsi;
    e->spsi = (double)elbow * sqrt(1.0 - cpsi * cpsi);
    return 1;
}

/* The joint angles of an elbow (theta1 and theta2 in (-pi, pi]). */
static void ik_angles(const double l[3], const double tip[2], const ik_elbow *e,
                      double theta3, double q[3])
{
    const double psi = atan2(e->spsi, e->cpsi), beta = atan2(e->wy, e->wx);
    q[0] = wrap_pi(atan2(tip[1], tip[0]) -
                   atan2(e->rho * e->spsi, l[0] + e->rho * e->cpsi));
    q[1] = wrap_pi(psi - beta);
    q[2] = theta3;
}

/* Two-link IK of the virtual arm. Returns 1 if a solution exists. */
static int ik_virtual(const double l[3], const double tip[2], double theta3,
                      int elbow, double q[3], double *sin_psi)
{
    ik_elbow e;
    if (!ik_elbow_eval(l, tip, cos(theta3), sin(theta3), elbow, &e))
        return 0;
    ik_angles(l, tip, &e, theta3, q);
    *sin_psi = e.spsi;
    return 1;
}

int jdt_ik(const jdt_robot *r, const double tip[2], double theta3, int elbow,
           double q[3], jdt_error *err)
{
    int rc;
    double s;
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!tip || !q)
        return err_set(err, JDT_E_NULL, "%s is NULL", tip ? "q" : "tip");
    if (elbow != 1 && elbow != -1)
        return err_set(err, JDT_E_ELBOW, "elbow = %d: must be +1 or -1",
                       elbow);
    if (!isfinite(tip[0]) || !isfinite(tip[1]) || !isfinite(theta3))
        return err_set(err, JDT_E_ARGUMENT,
                       "tip = (%.17g, %.17g), theta3 = %.17g: must be finite",
                       tip[0], tip[1], theta3);
    if (!ik_virtual(r->length, tip, theta3, elbow, q, &s))
        return err_set(err, JDT_E_INFEASIBLE,
                       "tip (%.17g, %.17g) is out of reach with theta3 = %.17g",
                       tip[0], tip[1], theta3);
    return JDT_OK;
}

/* Quadratics in w3, x[0] + x[1] w3 + x[2] w3^2: y = a x + b z */
static void q_lin(double a, const double x[3], double b, const double z[3],
                  double y[3])
{
    int i;
    for (i = 0; i < 3; i++)
        y[i] = a * x[i] + b * z[i];
}

/* the product of two affine functions (x0 + x1 w3)(z0 + z1 w3) */
static void q_mul(const double x[2], const double z[2], double y[3])
{
    y[0] = x[0] * z[0];
    y[1] = x[0] * z[1] + x[1] * z[0];
    y[2] = x[1] * z[1];
}

/* The row's w3-dependent terms as quadratics in w3 (task_row.pdd, ptau,
 * ptaud): the operations of task_state_eval's physics on coefficients.
 * With dtheta = (v0 + f w3, w3), the tip's velocity product Jdot qd and
 * the bias h are quadratic in w3, and ddtheta0 = Jinv (xdd - Jdot qd). */
static void row_quads(const task_ctx *c, task_row *r)
{
    const arm_coef *k = &c->arm;
    const double *l = k->l;
    const double As2 = k->A * r->s2, Bs23 = k->B * r->s23, Cs3 = k->C * r->s3;
    /* the absolute link rates wa, wb, wc and dtheta1, dtheta2, w3 */
    const double d0[2] = {r->v0[0], r->f[0]}, d1[2] = {r->v0[1], r->f[1]};
    const double wb[2] = {d0[0] + d1[0], d0[1] + d1[1]};
    const double wc[2] = {wb[0], wb[1] + 1.0};
    const double w3[2] = {0.0, 1.0};
    double sq[3][3], jx[3], jy[3], ax[3], ay[3], h[3][3], t[3];
    double a[2], b[2];
    int i;
    q_mul(d0, d0, sq[0]);
    q_mul(wb, wb, sq[1]);
    q_mul(wc, wc, sq[2]);
    for (i = 0; i < 3; i++) {
        /* Jdot qd = -sum_i l_i (abs rate i)^2 (cos phi_i, sin phi_i) */
        jx[i] = -(l[0] * r->cphi[0] * sq[0][i] + l[1] * r->cphi[1] * sq[1][i] +
                  l[2] * r->cphi[2] * sq[2][i]);
        jy[i] = -(l[0] * r->sphi[0] * sq[0][i] + l[1] * r->sphi[1] * sq[1][i] +
                  l[2] * r->sphi[2] * sq[2][i]);
        ax[i] = (i == 0 ? r->xdd[0] : 0.0) - jx[i];
        ay[i] = (i == 0 ? r->xdd[1] : 0.0) - jy[i];
    }
    q_lin(r->Jinv[0], ax, r->Jinv[1], ay, r->pdd[0]);
    q_lin(r->Jinv[2], ax, r->Jinv[3], ay, r->pdd[1]);
    /* arm_bias_eval with w1 = d0, w2 = d1, w12 = wb */
    {
        double p1[3], p2[3], c3[3];
        /* c3term = C s3 w3 (2 w12 + w3) */
        a[0] = 2.0 * wb[0];
        a[1] = 2.0 * wb[1] + 1.0;
        q_mul(w3, a, c3);
        /* h0 = -A s2 w2 (w1 + w12) - B s23 (w2 + w3)(w1 + w12 + w3) - c3term */
        a[0] = d0[0] + wb[0];
        a[1] = d0[1] + wb[1];
        q_mul(d1, a, p1);
        a[1] += 1.0;
        b[0] = d1[0];
        b[1] = d1[1] + 1.0;
        q_mul(b, a, p2);
        for (i = 0; i < 3; i++) {
            h[0][i] = -As2 * p1[i] - Bs23 * p2[i] - Cs3 * c3[i];
            h[1][i] = (As2 + Bs23) * sq[0][i] - Cs3 * c3[i];
            h[2][i] = Bs23 * sq[0][i] + Cs3 * sq[1][i];
        }
    }
    for (i = 0; i < 3; i++) {
        /* tau0 = D (ddtheta0_1, ddtheta0_2, 0) + h; tau_d0 less Dhat's part */
        t[0] = r->D.D11 * r->pdd[0][i] + r->D.D12 * r->pdd[1][i] + h[0][i];
        t[1] = r->D.D12 * r->pdd[0][i] + r->D.D22 * r->pdd[1][i] + h[1][i];
        t[2] = r->D.D13 * r->pdd[0][i] + r->D.D23 * r->pdd[1][i] + h[2][i];
        r->ptau[0][i] = t[0];
        r->ptau[1][i] = t[1];
        r->ptau[2][i] = t[2];
        r->ptaud[0][i] = t[0] - k->d1 * r->pdd[0][i];
        r->ptaud[1][i] = t[1] - k->d2 * r->pdd[1][i];
        r->ptaud[2][i] = t[2];
    }
}

void task_at_eval(const task_ctx *c, double t, task_at *a)
{
    path_point(&c->path, t, a->x, a->xd, a->xdd);
}

/* (a + i b)(c + i d) into y */
static void c_mul(const double x[2], const double z[2], double y[2])
{
    const double re = x[0] * z[0] - x[1] * z[1], im = x[0] * z[1] + x[1] * z[0];
    y[0] = re;
    y[1] = im;
}

int task_row_eval_at(const task_ctx *c, const task_at *a, double theta3,
                     double c3, double s3, int angles, task_row *r)
{
    const double *l = c->arm.l;
    const arm_coef *k = &c->arm;
    const double *x = a->x;
    double ex[3], ey[3], J1[2], J2[2], J3[2], det, f3, rho, cpsi, spsi;
    double e0[2], e1[2], e2[2], ep[2], eb[2], e23[2];
    const double e3[2] = {c3, s3};
    ik_elbow ik;
    int i;

    r->xd[0] = a->xd[0];
    r->xd[1] = a->xd[1];
    r->xdd[0] = a->xdd[0];
    r->xdd[1] = a->xdd[1];
    r->ik = 0;
    r->feasible = 0;
    r->sin_psi = 0.0;
    r->a1 = 0.0;
    if (!ik_elbow_eval(l, x, c3, s3, c->elbow, &ik))
        return 0;
    rho = ik.rho;
    cpsi = ik.cpsi;
    spsi = ik.spsi;
    r->ik = 1;
    r->sin_psi = spsi;
    /* the links' directions as unit complex numbers, without trig:
     * tip = e^{i theta1} (l1 + rho e^{i psi}), theta2 = psi - beta */
    ep[0] = cpsi;
    ep[1] = spsi;
    {
        const double irho = 1.0 / rho;
        eb[0] = ik.wx * irho;
        eb[1] = -ik.wy * irho; /* e^{-i beta} */
    }
    {
        const double X = l[0] + rho * cpsi, Y = rho * spsi, den = X * X + Y * Y;
        if (den > 0.0) {
            const double iden = 1.0 / den;
            e0[0] = (x[0] * X + x[1] * Y) * iden;
            e0[1] = (x[1] * X - x[0] * Y) * iden;
        } else {
            const double th0 = atan2(x[1], x[0]) - atan2(Y, X);
            e0[0] = cos(th0);
            e0[1] = sin(th0);
        }
    }
    c_mul(ep, eb, e1);  /* e^{i theta2} */
    c_mul(e1, e3, e23); /* e^{i (theta2 + theta3)} */
    r->cphi[0] = e0[0];
    r->sphi[0] = e0[1];
    c_mul(e0, e1, e2); /* e^{i phi2} */
    r->cphi[1] = e2[0];
    r->sphi[1] = e2[1];
    c_mul(e2, e3, e2); /* e^{i phi3} */
    r->cphi[2] = e2[0];
    r->sphi[2] = e2[1];
    if (angles) {
        ik_angles(l, x, &ik, theta3, r->theta);
        r->phi[0] = r->theta[0];
        r->phi[1] = r->phi[0] + r->theta[1];
        r->phi[2] = r->phi[1] + theta3;
    } else {
        r->theta[0] = r->theta[1] = NAN;
        r->phi[0] = r->phi[1] = r->phi[2] = NAN;
    }
    r->theta[2] = theta3;
    for (i = 0; i < 3; i++) {
        ex[i] = l[i] * r->cphi[i];
        ey[i] = l[i] * r->sphi[i];
    }
    J3[0] = -ey[2];
    J3[1] = ex[2];
    J2[0] = J3[0] - ey[1];
    J2[1] = J3[1] + ex[1];
    J1[0] = J2[0] - ey[0];
    J1[1] = J2[1] + ex[0];
    det = J1[0] * J2[1] - J2[0] * J1[1];
    {
        const double idet = 1.0 / det;
        r->Jinv[0] = J2[1] * idet;
        r->Jinv[1] = -J2[0] * idet;
        r->Jinv[2] = -J1[1] * idet;
        r->Jinv[3] = J1[0] * idet;
    }
    r->f[0] = -(r->Jinv[0] * J3[0] + r->Jinv[1] * J3[1]);
    r->f[1] = -(r->Jinv[2] * J3[0] + r->Jinv[3] * J3[1]);
    r->v0[0] = r->Jinv[0] * r->xd[0] + r->Jinv[1] * r->xd[1];
    r->v0[1] = r->Jinv[2] * r->xd[0] + r->Jinv[3] * r->xd[1];

    r->c2 = e1[0];
    r->s2 = e1[1];
    r->s3 = s3;
    r->c3 = c3;
    r->c23 = e23[0];
    r->s23 = e23[1];
    r->D = arm_inertia_eval(k, r->c2, r->c3, r->c23);
    {
        const double fv[3] = {r->f[0], r->f[1], 1.0};
        arm_mul(&r->D, fv, r->tau1);
    }
    r->taud1[0] = r->tau1[0] - k->d1 * r->f[0];
    r->taud1[1] = r->tau1[1] - k->d2 * r->f[1];
    r->taud1[2] = r->tau1[2] - k->d3;
    r->a1 = r->tau1[2];
    row_quads(c, r);
    f3 = fabs(r->sin_psi);
    r->feasible = f3 >= c->sing_min && fabs(r->a1) >= c->a1_min;
    return r->feasible;
}

int task_row_eval(const task_ctx *c, double t, double theta3, task_row *r)
{
    task_at a;
    task_at_eval(c, t, &a);
    return task_row_eval_at(c, &a, theta3, cos(theta3), sin(theta3), 1, r);
}

void task_state_eval(const task_ctx *c, const task_row *r, double w3,
                     task_state *s)
{
    int i;
    (void)c;
    s->dtheta[0] = r->v0[0] + r->f[0] * w3;
    s->dtheta[1] = r->v0[1] + r->f[1] * w3;
    s->dtheta[2] = w3;
    s->ddtheta0[0] = task_quad(r->pdd[0], w3);
    s->ddtheta0[1] = task_quad(r->pdd[1], w3);
    s->ddtheta0[2] = 0.0;
    for (i = 0; i < 3; i++) {
        s->tau0[i] = task_quad(r->ptau[i], w3);
        s->taud0[i] = task_quad(r->ptaud[i], w3);
    }
    s->a0 = s->tau0[2];
}

int jdt_resolve(const jdt_problem *p, double t, double theta3, double dtheta3,
                jdt_resolved *out, jdt_error *err)
{
    task_ctx c;
    task_row r;
    task_state s;
    int rc, i;
    if (!p || !out)
        return err_set(err, JDT_E_NULL, "%s is NULL", p ? "out" : "problem");
    if ((rc = jdt_robot_validate(&p->robot, err)) ||
        (rc = path_validate(&p->path, err)))
        return rc;
    if (p->elbow != 1 && p->elbow != -1)
        return err_set(err, JDT_E_ELBOW, "elbow = %d: must be +1 or -1",
                       p->elbow);
    if (!(isfinite(p->sing_min) && p->sing_min > 0.0 && p->sing_min < 1.0))
        return err_set(err, JDT_E_THRESHOLD,
                       "sing_min = %.17g: must be finite, in (0, 1)",
                       p->sing_min);
    if (!(isfinite(p->a1_min) && p->a1_min > 0.0))
        return err_set(err, JDT_E_THRESHOLD,
                       "a1_min = %.17g: must be finite and > 0", p->a1_min);
    if (!isfinite(t) || !isfinite(theta3) || !isfinite(dtheta3))
        return err_set(err, JDT_E_ARGUMENT,
                       "t = %.17g, theta3 = %.17g, dtheta3 = %.17g: must be "
                       "finite",
                       t, theta3, dtheta3);
    for (i = 0; i < 3; i++) /* NaN until computed */
        out->theta[i] = out->dtheta[i] = out->ddtheta0[i] = out->ddtheta1[i] =
            out->tau0[i] = out->tau1[i] = out->tau_d0[i] = out->tau_d1[i] = NAN;
    out->a0 = out->a1 = out->sin_psi = out->tip[0] = out->tip[1] = NAN;
    task_ctx_init(&c, p);
    task_row_eval(&c, t, theta3, &r);
    {
        double x[2];
        path_point(&p->path, t, x, NULL, NULL);
        if (!r.ik) {
            /* no IK at all */
            for (i = 0; i < 3; i++)
                out->theta[i] = NAN;
            out->theta[2] = theta3;
            out->sin_psi = 0.0;
            out->a1 = 0.0;
            return err_set(err, JDT_E_INFEASIBLE,
                           "no inverse kinematics at t = %.17g: tip (%.17g, "
                           "%.17g) out of reach with theta3 = %.17g",
                           t, x[0], x[1], theta3);
        }
    }
    task_state_eval(&c, &r, dtheta3, &s);
    for (i = 0; i < 3; i++) {
        out->theta[i] = r.theta[i];
        out->dtheta[i] = s.dtheta[i];
        out->ddtheta0[i] = s.ddtheta0[i];
        out->tau0[i] = s.tau0[i];
        out->tau1[i] = r.tau1[i];
        out->tau_d0[i] = s.taud0[i];
        out->tau_d1[i] = r.taud1[i];
    }
    out->ddtheta1[0] = r.f[0];
    out->ddtheta1[1] = r.f[1];
    out->ddtheta1[2] = 1.0;
    out->a0 = s.a0;
    out->a1 = r.a1;
    out->sin_psi = r.sin_psi;
    out->tip[0] = c.arm.l[0] * cos(r.phi[0]) + c.arm.l[1] * cos(r.phi[1]) +
                  c.arm.l[2] * cos(r.phi[2]);
    out->tip[1] = c.arm.l[0] * sin(r.phi[0]) + c.arm.l[1] * sin(r.phi[1]) +
                  c.arm.l[2] * sin(r.phi[2]);
    for (i = 0; i < 3; i++) {
        if (!isfinite(out->dtheta[i]) || !isfinite(out->tau0[i]) ||
            !isfinite(out->tau1[i]) || !isfinite(out->ddtheta0[i]))
            return err_set(err, JDT_E_ARGUMENT,
                           "t = %.17g, theta3 = %.17g, dtheta3 = %.17g: the "
                           "result overflows (joint %d is not finite)",
                           t, theta3, dtheta3, i + 1);
    }
    if (!r.feasible) {
        if (fabs(r.sin_psi) < p->sing_min)
            return err_set(err, JDT_E_INFEASIBLE,
                           "near-singular at t = %.17g, theta3 = %.17g: "
                           "|sin(psi)| = %.3g < sing_min = %.3g",
                           t, theta3, fabs(r.sin_psi), p->sing_min);
        return err_set(err, JDT_E_INFEASIBLE,
                       "tau3 cannot act at t = %.17g, theta3 = %.17g: |a1| = "
                       "%.3g < a1_min = %.3g",
                       t, theta3, fabs(r.a1), p->a1_min);
    }
    return JDT_OK;
}
