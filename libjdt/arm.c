/*
 * arm.c - closed-form dynamics and kinematics of the 3R planar arm
 * (the paper's eqs 5-11, corrected; derivation in README "Dynamics").
 *
 * Invariant: D, h, tau and tau_d are evaluated only through the inline
 * kernels in internal.h, so the DP, the trace and jdt_dynamics() share one
 * formula.  The batch loop below is branch-free per row.
 */
#include "internal.h"

void arm_coef_init(arm_coef *c, const jdt_robot *r)
{
    const double l1 = r->length[0], l2 = r->length[1], l3 = r->length[2];
    const double m1 = r->mass[0], m2 = r->mass[1], m3 = r->mass[2];
    c->l[0] = l1;
    c->l[1] = l2;
    c->l[2] = l3;
    /* eqs 6-8 */
    c->d1 = m1 * l1 * l1 / 3.0 + m2 * l2 * l2 / 3.0 + m3 * l3 * l3 / 3.0 +
            m2 * l1 * l1 + m3 * l1 * l1 + m3 * l2 * l2;
    c->d2 = m2 * l2 * l2 / 3.0 + m3 * l3 * l3 / 3.0 + m3 * l2 * l2;
    c->d3 = m3 * l3 * l3 / 3.0;
    c->A = l1 * l2 * (0.5 * m2 + m3);
    c->B = 0.5 * m3 * l1 * l3;
    c->C = 0.5 * m3 * l2 * l3;
}

int jdt_robot_validate(const jdt_robot *r, jdt_error *err)
{
    int i;
    if (!r)
        return err_set(err, JDT_E_NULL, "robot is NULL");
    for (i = 0; i < 3; i++) {
        if (!(isfinite(r->length[i]) && r->length[i] > 0.0))
            return err_set(err, JDT_E_LENGTH,
                           "robot.length[%d] = %.17g: must be finite and > 0",
                           i, r->length[i]);
    }
    for (i = 0; i < 3; i++) {
        if (!(isfinite(r->mass[i]) && r->mass[i] > 0.0))
            return err_set(err, JDT_E_MASS,
                           "robot.mass[%d] = %.17g: must be finite and > 0", i,
                           r->mass[i]);
    }
    return JDT_OK;
}

static int check_vec(const double *v, int n, const char *name, size_t row,
                     jdt_error *err)
{
    int j;
    for (j = 0; j < n; j++)
        if (!isfinite(v[j]))
            return err_set(err, JDT_E_ARGUMENT,
                           "%s[%zu][%d] = %.17g: must be finite", name, row, j,
                           v[j]);
    return JDT_OK;
}

int jdt_inertia(const jdt_robot *r, const double q[3], double D[9],
                jdt_error *err)
{
    arm_coef k;
    arm_inertia M;
    int rc;
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!q || !D)
        return err_set(err, JDT_E_NULL, "%s is NULL", q ? "D" : "q");
    if ((rc = check_vec(q, 3, "q", 0, err)))
        return rc;
    arm_coef_init(&k, r);
    M = arm_inertia_eval(&k, cos(q[1]), cos(q[2]), cos(q[1] + q[2]));
    D[0] = M.D11, D[1] = M.D12, D[2] = M.D13;
    D[3] = M.D12, D[4] = M.D22, D[5] = M.D23;
    D[6] = M.D13, D[7] = M.D23, D[8] = M.D33;
    return JDT_OK;
}

int jdt_constant_inertia(const jdt_robot *r, double Dhat[3], jdt_error *err)
{
    arm_coef k;
    int rc;
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!Dhat)
        return err_set(err, JDT_E_NULL, "Dhat is NULL");
    arm_coef_init(&k, r);
    Dhat[0] = k.d1;
    Dhat[1] = k.d2;
    Dhat[2] = k.d3;
    return JDT_OK;
}

/* One row of the batch: tau = D qdd + h, tau_d = tau - diag(Dhat) qdd. */
static inline void dyn_row(const arm_coef *k, const double *q, const double *qd,
                           const double *qdd, double *tau, double *taud)
{
    const double q23 = q[1] + q[2];
    const arm_inertia D = arm_inertia_eval(k, cos(q[1]), cos(q[2]), cos(q23));
    double h[3], t[3];
    arm_bias_eval(k, sin(q[1]), sin(q[2]), sin(q23), qd[0], qd[1], qd[2], h);
    arm_mul(&D, qdd, t);
    tau[0] = t[0] + h[0];
    tau[1] = t[1] + h[1];
    tau[2] = t[2] + h[2];
    taud[0] = tau[0] - k->d1 * qdd[0];
    taud[1] = tau[1] - k->d2 * qdd[1];
    taud[2] = tau[2] - k->d3 * qdd[2];
}

int jdt_dynamics(const jdt_robot *r, size_t n, const double *q,
                 const double *qd, const double *qdd, double *tau,
                 double *tau_d, jdt_error *err)
{
    arm_coef k;
    size_t i;
    int rc;
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!q || !qd || !qdd)
        return err_set(err, JDT_E_NULL, "%s is NULL",
                       !q ? "q" : !qd ? "qd" : "qdd");
    for (i = 0; i < n; i++) {
        if ((rc = check_vec(q + 3 * i, 3, "q", i, err)) ||
            (rc = check_vec(qd + 3 * i, 3, "qd", i, err)) ||
            (rc = check_vec(qdd + 3 * i, 3, "qdd", i, err)))
            return rc;
    }
    arm_coef_init(&k, r);
    for (i = 0; i < n; i++) {
        double t[3], d[3];
        dyn_row(&k, q + 3 * i, qd + 3 * i, qdd + 3 * i, t, d);
        if (!(isfinite(t[0]) && isfinite(t[1]) && isfinite(t[2])))
            return err_set(err, JDT_E_ARGUMENT,
                           "row %zu: tau overflows (qd = (%.3g, %.3g, %.3g), "
                           "qdd = (%.3g, %.3g, %.3g))",
                           i, qd[3 * i], qd[3 * i + 1], qd[3 * i + 2],
                           qdd[3 * i], qdd[3 * i + 1], qdd[3 * i + 2]);
        if (tau) {
            tau[3 * i] = t[0];
            tau[3 * i + 1] = t[1];
            tau[3 * i + 2] = t[2];
        }
        if (tau_d) {
            tau_d[3 * i] = d[0];
            tau_d[3 * i + 1] = d[1];
            tau_d[3 * i + 2] = d[2];
        }
    }
    return JDT_OK;
}

int jdt_fk(const jdt_robot *r, const double q[3], double tip[2],
           jdt_error *err)
{
    int rc;
    double p1, p2, p3;
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!q || !tip)
        return err_set(err, JDT_E_NULL, "%s is NULL", q ? "tip" : "q");
    if ((rc = check_vec(q, 3, "q", 0, err)))
        return rc;
    p1 = q[0];
    p2 = p1 + q[1];
    p3 = p2 + q[2];
    tip[0] = r->length[0] * cos(p1) + r->length[1] * cos(p2) +
             r->length[2] * cos(p3);
    tip[1] = r->length[0] * sin(p1) + r->length[1] * sin(p2) +
             r->length[2] * sin(p3);
    return JDT_OK;
}

int jdt_jacobian(const jdt_robot *r, const double q[3], const double qd[3],
                 double J[6], double Jdot_qd[2], jdt_error *err)
{
    int rc, i;
    double phi[3], w[3], ex[3], ey[3];
    if ((rc = jdt_robot_validate(r, err)))
        return rc;
    if (!q)
        return err_set(err, JDT_E_NULL, "q is NULL");
    if (Jdot_qd && !qd)
        return err_set(err, JDT_E_NULL, "qd is NULL");
    if ((rc = check_vec(q, 3, "q", 0, err)))
        return rc;
    if (qd && (rc = check_vec(qd, 3, "qd", 0, err)))
        return rc;
    phi[0] = q[0];
    phi[1] = phi[0] + q[1];
    phi[2] = phi[1] + q[2];
    for (i = 0; i < 3; i++) {
        ex[i] = r->length[i] * cos(phi[i]);
        ey[i] = r->length[i] * sin(phi[i]);
    }
    if (J) {
        /* column j: z x (tip - joint j) */
        double sx = 0.0, sy = 0.0;
        for (i = 2; i >= 0; i--) {
            sx += ex[i];
            sy += ey[i];
            J[i] = -sy;
            J[3 + i] = sx;
        }
    }
    if (Jdot_qd) {
        w[0] = qd[0];
        w[1] = w[0] + qd[1];
        w[2] = w[1] + qd[2];
        Jdot_qd[0] = Jdot_qd[1] = 0.0;
        for (i = 0; i < 3; i++) {
            Jdot_qd[0] -= ex[i] * w[i] * w[i];
            Jdot_qd[1] -= ey[i] * w[i] * w[i];
        }
    }
    return JDT_OK;
}
