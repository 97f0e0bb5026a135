/*
 * test-model.c - independent verification of the libjdt 3R planar arm model.
 *
 * Every quantity the library computes is compared with a formulation written
 * here from first principles; no library output serves as its own oracle.
 *
 *   dynamics    jdt_dynamics (tau, tau_d) and jdt_inertia against a planar
 *               recursive Newton-Euler (RNE) implementation (D column j = RNE
 *               torque at qd = 0, qdd = e_j); jdt_constant_inertia against the
 *               constant Fourier component of the RNE D_ii(q) (mean over a
 *               uniform grid in q2, q3) and against the paper's eqs 6-8.
 *   lagrangian  jdt_dynamics tau against tau_i = d/dt dT/dqd_i - dT/dq_i, the
 *               kinetic energy T written from the link COM velocities and
 *               angular velocities, differentiated numerically.
 *   kinematics  jdt_fk against sum l_i e^{i phi_i}; jdt_jacobian J against
 *               its analytic form and central differences of that FK; Jdot*qd
 *               against the analytic centripetal term and central differences
 *               of J(q + qd eps) qd.
 *   ik          jdt_ik round trips (FK(ik) == tip, ik(FK(q)) == q mod 2 pi),
 *               unreachable tips and an invalid elbow argument.
 *   resolve     jdt_path_eval against the closed-form time profiles;
 *               jdt_resolve against the test's own IK, FK, Jacobian, Jdot,
 *               RNE and tau_d, its feasibility verdict against the test's own
 *               classification, and its velocities/accelerations against
 *               central differences of resolved motions along a trajectory.
 *
 * The model: 3 revolute joints with relative angles in a horizontal plane;
 * link i is a uniform rod of mass m_i and length l_i (COM at l_i / 2, inertia
 * m_i l_i^2 / 12 about it); absolute link angles phi1 = q1, phi2 = q1 + q2,
 * phi3 = q1 + q2 + q3.
 *
 * Comparisons use |a - b| <= tol * max(1, |b|, scale) with the scale named at
 * each check (see close_enough()).  Random data come from a fixed-seed
 * splitmix64 generator, so every run checks the same states.
 */
#include <check.h>
#include <jdt.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

/* ------------------------------------------------------------------------ */
/* Deterministic random numbers (splitmix64)                                 */
/* ------------------------------------------------------------------------ */

static uint64_t rng_state;

static void rng_seed(uint64_t seed) { rng_state = seed; }

static double rng_unit(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0); /* [0, 1) */
}

static double rng_range(double lo, double hi)
{
    return lo + (hi - lo) * rng_unit();
}

static void random_robot(jdt_robot *r)
{
    int i;
    for (i = 0; i < 3; i++) {
        r->length[i] = rng_range(0.2, 2.0);
        r->mass[i] = rng_range(0.5, 20.0);
    }
}

static void random_state(double q[3], double qd[3], double qdd[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        q[i] = rng_range(-PI, PI);
        qd[i] = rng_range(-5.0, 5.0);
        qdd[i] = rng_range(-20.0, 20.0);
    }
}

/* ------------------------------------------------------------------------ */
/* Small numeric helpers                                                     */
/* ------------------------------------------------------------------------ */

static double max3(double a, double b, double c)
{
    return fmax(a, fmax(b, c));
}

static double maxabs3(const double v[3])
{
    return max3(fabs(v[0]), fabs(v[1]), fabs(v[2]));
}

/* |a - b| <= tol * max(1, |b|, scale); false for NaN. */
static int close_enough(double a, double b, double tol, double scale)
{
    return fabs(a - b) <= tol * max3(1.0, fabs(b), scale);
}

/* a - b reduced to [-pi, pi]. */
static double angle_diff(double a, double b)
{
    return remainder(a - b, 2.0 * PI);
}

static const char *robot_str(const jdt_robot *r, char *buf, size_t n)
{
    snprintf(buf, n, "l=(%.17g, %.17g, %.17g) m=(%.17g, %.17g, %.17g)",
             r->length[0], r->length[1], r->length[2], r->mass[0],
             r->mass[1], r->mass[2]);
    return buf;
}

static const char *vec3_str(const double v[3], char *buf, size_t n)
{
    snprintf(buf, n, "(%.17g, %.17g, %.17g)", v[0], v[1], v[2]);
    return buf;
}

/* ------------------------------------------------------------------------ */
/* Oracle: kinematics                                                        */
/* ------------------------------------------------------------------------ */

/* Absolute link angles and angular velocities. */
static void absolute(const double q[3], const double qd[3], double phi[3],
                     double om[3])
{
    double p = 0.0, w = 0.0;
    int i;
    for (i = 0; i < 3; i++) {
        p += q[i];
        phi[i] = p;
        if (qd && om) {
            w += qd[i];
            om[i] = w;
        }
    }
}

/* Tip = sum_i l_i e^{i phi_i}. */
static void my_fk(const jdt_robot *r, const double q[3], double tip[2])
{
    double phi[3];
    int i;
    absolute(q, NULL, phi, NULL);
    tip[0] = tip[1] = 0.0;
    for (i = 0; i < 3; i++) {
        tip[0] += r->length[i] * cos(phi[i]);
        tip[1] += r->length[i] * sin(phi[i]);
    }
}

/* J[k][j] = d tip_k / d q_j: joint j moves links j..2. */
static void my_jacobian(const jdt_robot *r, const double q[3], double J[6])
{
    double phi[3];
    int j, k;
    absolute(q, NULL, phi, NULL);
    for (j = 0; j < 3; j++) {
        J[j] = J[3 + j] = 0.0;
        for (k = j; k < 3; k++) {
            J[j] -= r->length[k] * sin(phi[k]);
            J[3 + j] += r->length[k] * cos(phi[k]);
        }
    }
}

/* Jdot*qd = tip acceleration at qdd = 0 = -sum_k l_k omega_k^2 e^{i phi_k}. */
static void my_jdot_qd(const jdt_robot *r, const double q[3],
                       const double qd[3], double out[2])
{
    double phi[3], om[3];
    int k;
    absolute(q, qd, phi, om);
    out[0] = out[1] = 0.0;
    for (k = 0; k < 3; k++) {
        out[0] -= r->length[k] * om[k] * om[k] * cos(phi[k]);
        out[1] -= r->length[k] * om[k] * om[k] * sin(phi[k]);
    }
}

/* ------------------------------------------------------------------------ */
/* Oracle: recursive Newton-Euler                                            */
/* ------------------------------------------------------------------------ */

/*
 * Forward: angular velocity w_i and acceleration a_i of link i (sums of the
 * relative rates), linear acceleration of joint i's origin (joint 1 fixed)
 * and of the COM of link i, with u_i = e^{i phi_i}, perp(u) = (-u_y, u_x):
 *   acc(x at distance s along link i) = acc(joint i) + a_i s perp(u_i)
 *                                       - w_i^2 s u_i.
 * Backward: f_i, the force link i-1 exerts on link i, and n_i, the moment
 * about joint i that link i-1 exerts on link i (f_4 = n_4 = 0):
 *   f_i = f_{i+1} + m_i acc_c,i
 *   n_i = n_{i+1} + (l_i u_i) x f_{i+1} + (l_i/2 u_i) x m_i acc_c,i + I_i a_i
 * and the joint torque tau_i = n_i.
 */
static void rne(const jdt_robot *r, const double q[3], const double qd[3],
                const double qdd[3], double tau[3])
{
    double phi = 0.0, w = 0.0, a = 0.0;
    double ux[3], uy[3], al[3], acx[3], acy[3];
    double apx = 0.0, apy = 0.0;
    double fx = 0.0, fy = 0.0, n = 0.0;
    int i;

    for (i = 0; i < 3; i++) {
        double l = r->length[i], tx, ty;
        phi += q[i];
        w += qd[i];
        a += qdd[i];
        ux[i] = cos(phi);
        uy[i] = sin(phi);
        al[i] = a;
        /* acceleration per unit distance along the link */
        tx = -a * uy[i] - w * w * ux[i];
        ty = a * ux[i] - w * w * uy[i];
        acx[i] = apx + 0.5 * l * tx;
        acy[i] = apy + 0.5 * l * ty;
        apx += l * tx;
        apy += l * ty;
    }
    for (i = 2; i >= 0; i--) {
        double l = r->length[i], m = r->mass[i];
        double Fx = m * acx[i], Fy = m * acy[i];
        n += l * (ux[i] * fy - uy[i] * fx)
             + 0.5 * l * (ux[i] * Fy - uy[i] * Fx)
             + m * l * l / 12.0 * al[i];
        fx += Fx;
        fy += Fy;
        tau[i] = n;
    }
}

/* D(q), column j = RNE(q, 0, e_j). */
static void rne_inertia(const jdt_robot *r, const double q[3], double D[9])
{
    static const double zero[3] = {0.0, 0.0, 0.0};
    int i, j;
    for (j = 0; j < 3; j++) {
        double e[3] = {0.0, 0.0, 0.0}, col[3];
        e[j] = 1.0;
        rne(r, q, zero, e, col);
        for (i = 0; i < 3; i++)
            D[3 * i + j] = col[i];
    }
}

/* Paper eqs 6-8 for uniform rods. */
static void paper_dhat(const jdt_robot *r, double Dhat[3])
{
    double l1 = r->length[0], l2 = r->length[1], l3 = r->length[2];
    double m1 = r->mass[0], m2 = r->mass[1], m3 = r->mass[2];
    Dhat[0] = m1 * l1 * l1 / 3.0 + m2 * l2 * l2 / 3.0 + m3 * l3 * l3 / 3.0
              + m2 * l1 * l1 + m3 * l1 * l1 + m3 * l2 * l2;
    Dhat[1] = m2 * l2 * l2 / 3.0 + m3 * l3 * l3 / 3.0 + m3 * l2 * l2;
    Dhat[2] = m3 * l3 * l3 / 3.0;
}

/*
 * Constant part of D_ii(q) = a + b cos q2 + c cos q3 + d cos(q2 + q3): the
 * mean over a uniform N x N grid in (q2, q3) (N >= 2 annihilates every
 * first-harmonic term exactly).  q1 is arbitrary (D does not depend on it).
 */
static void grid_dhat(const jdt_robot *r, double q1, double Dhat[3])
{
    enum { N = 8 };
    int a, b, i;
    Dhat[0] = Dhat[1] = Dhat[2] = 0.0;
    for (a = 0; a < N; a++)
        for (b = 0; b < N; b++) {
            double q[3], D[9];
            q[0] = q1;
            q[1] = -PI + 2.0 * PI * a / N;
            q[2] = -PI + 2.0 * PI * b / N;
            rne_inertia(r, q, D);
            for (i = 0; i < 3; i++)
                Dhat[i] += D[4 * i] / (N * N);
        }
}

/* tau_d = tau - diag(Dhat) qdd (eq 4 rearranged). */
static void rne_tau_d(const jdt_robot *r, const double qdd[3],
                      const double tau[3], double tau_d[3])
{
    double Dhat[3];
    int i;
    paper_dhat(r, Dhat);
    for (i = 0; i < 3; i++)
        tau_d[i] = tau[i] - Dhat[i] * qdd[i];
}

/*
 * Natural torque scale of a state: the largest torque component, or the size
 * of the individual inertial and velocity-product terms, max|D_ij| times
 * (sum|qdd_j| + (sum|qd_j|)^2), whichever is larger.  Rounding in any
 * correct formulation is a few ulps of that scale, even where the terms
 * cancel; a wrong term is O(1) of it.
 */
static double torque_scale(const jdt_robot *r, const double q[3],
                           const double qd[3], const double qdd[3],
                           const double tau[3])
{
    double D[9], dmax = 0.0, sa = 0.0, sv = 0.0;
    int i;
    rne_inertia(r, q, D);
    for (i = 0; i < 9; i++)
        dmax = fmax(dmax, fabs(D[i]));
    for (i = 0; i < 3; i++) {
        sa += fabs(qdd[i]);
        sv += fabs(qd[i]);
    }
    return fmax(maxabs3(tau), dmax * (sa + sv * sv));
}

/* ------------------------------------------------------------------------ */
/* Oracle: Lagrangian                                                        */
/* ------------------------------------------------------------------------ */

/* T = sum_i m_i |v_c,i|^2 / 2 + I_i w_i^2 / 2 (no potential: horizontal). */
static double kinetic(const jdt_robot *r, const double q[3],
                      const double qd[3])
{
    double phi[3], om[3], vx = 0.0, vy = 0.0, T = 0.0;
    int i;
    absolute(q, qd, phi, om);
    for (i = 0; i < 3; i++) {
        double l = r->length[i], m = r->mass[i];
        double px = -om[i] * sin(phi[i]), py = om[i] * cos(phi[i]);
        double cx = vx + 0.5 * l * px, cy = vy + 0.5 * l * py;
        T += 0.5 * m * (cx * cx + cy * cy)
             + 0.5 * (m * l * l / 12.0) * om[i] * om[i];
        vx += l * px;
        vy += l * py;
    }
    return T;
}

/* dT/dqd_i: T is quadratic in qd, so a central difference with unit step is
 * exact up to rounding. */
static double dT_dqd(const jdt_robot *r, const double q[3],
                     const double qd[3], int i)
{
    double p[3], m[3];
    memcpy(p, qd, sizeof p);
    memcpy(m, qd, sizeof m);
    p[i] += 1.0;
    m[i] -= 1.0;
    return 0.5 * (kinetic(r, q, p) - kinetic(r, q, m));
}

/*
 * tau_i = d/dt dT/dqd_i - dT/dq_i by central differences of step h: the time
 * derivative along (q + qd t, qd + qdd t), the q derivative along e_i.
 */
static void lagrange_tau(const jdt_robot *r, const double q[3],
                         const double qd[3], const double qdd[3], double h,
                         double tau[3])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        double qp[3], qm[3], vp[3], vm[3], ddt, dq;
        for (j = 0; j < 3; j++) {
            qp[j] = q[j] + h * qd[j];
            qm[j] = q[j] - h * qd[j];
            vp[j] = qd[j] + h * qdd[j];
            vm[j] = qd[j] - h * qdd[j];
        }
        ddt = (dT_dqd(r, qp, vp, i) - dT_dqd(r, qm, vm, i)) / (2.0 * h);
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[i] += h;
        qm[i] -= h;
        dq = (kinetic(r, qp, qd) - kinetic(r, qm, qd)) / (2.0 * h);
        tau[i] = ddt - dq;
    }
}

/* ------------------------------------------------------------------------ */
/* Oracle: IK for the virtual two-link arm                                   */
/* ------------------------------------------------------------------------ */

/* l2 + l3 e^{i theta3} = rho e^{i beta}. */
static void virtual_link(const jdt_robot *r, double theta3, double *rho,
                         double *beta)
{
    double x = r->length[1] + r->length[2] * cos(theta3);
    double y = r->length[2] * sin(theta3);
    *rho = hypot(x, y);
    *beta = atan2(y, x);
}

/* cos(psi) of the virtual elbow needed to reach tip with this theta3. */
static double virtual_cos_psi(const jdt_robot *r, const double tip[2],
                              double theta3)
{
    double rho, beta, l1 = r->length[0];
    double rr = tip[0] * tip[0] + tip[1] * tip[1];
    virtual_link(r, theta3, &rho, &beta);
    return (rr - l1 * l1 - rho * rho) / (2.0 * l1 * rho);
}

/* Law-of-cosines IK; the caller ensures |cos psi| <= 1. */
static void my_ik(const jdt_robot *r, const double tip[2], double theta3,
                  int elbow, double q[3])
{
    double rho, beta, l1 = r->length[0];
    double c = fmax(-1.0, fmin(1.0, virtual_cos_psi(r, tip, theta3)));
    double s = elbow * sqrt(1.0 - c * c);
    double psi = atan2(s, c);
    virtual_link(r, theta3, &rho, &beta);
    q[0] = atan2(tip[1], tip[0]) - atan2(rho * s, l1 + rho * c);
    q[1] = psi - beta;
    q[2] = theta3;
}

static double my_sin_psi(const jdt_robot *r, const double q[3])
{
    double rho, beta;
    virtual_link(r, q[2], &rho, &beta);
    return sin(q[1] + beta);
}

/*
 * Coefficient of alpha = ddtheta3 in the dependent accelerations: with
 * theta3'' = alpha, J ddtheta = const forces J_{:,0:2} x = -J_{:,2} alpha.
 */
static void my_ddtheta1(const jdt_robot *r, const double q[3], double d1[3])
{
    double J[6], det;
    my_jacobian(r, q, J);
    det = J[0] * J[4] - J[1] * J[3];
    d1[0] = (-J[2] * J[4] + J[1] * J[5]) / det;
    d1[1] = (-J[0] * J[5] + J[3] * J[2]) / det;
    d1[2] = 1.0;
}

/* ------------------------------------------------------------------------ */
/* dynamics                                                                  */
/* ------------------------------------------------------------------------ */

START_TEST(test_dynamics_rne)
{
    enum { ROBOTS = 200, ROWS = 8 };
    int k, row, i;
    rng_seed(0x6A64742D64796E31ULL);
    for (k = 0; k < ROBOTS; k++) {
        jdt_robot r;
        double q[3 * ROWS], qd[3 * ROWS], qdd[3 * ROWS];
        double tau[3 * ROWS], tau_d[3 * ROWS];
        double tau_only[3 * ROWS], tau_d_only[3 * ROWS];
        jdt_error err;
        int rc;
        char rb[160];

        random_robot(&r);
        for (row = 0; row < ROWS; row++)
            random_state(q + 3 * row, qd + 3 * row, qdd + 3 * row);
        rc = jdt_dynamics(&r, ROWS, q, qd, qdd, tau, tau_d, &err);
        ck_assert_msg(rc == 0, "jdt_dynamics: %d (%s)", rc, err.message);
        /* Each output alone must give the same numbers. */
        rc = jdt_dynamics(&r, ROWS, q, qd, qdd, tau_only, NULL, NULL);
        ck_assert_int_eq(rc, 0);
        rc = jdt_dynamics(&r, ROWS, q, qd, qdd, NULL, tau_d_only, NULL);
        ck_assert_int_eq(rc, 0);

        for (row = 0; row < ROWS; row++) {
            const double *qr = q + 3 * row, *vr = qd + 3 * row;
            const double *ar = qdd + 3 * row;
            double ref[3], ref_d[3], scale;
            char sq[80], sv[80], sa[80];
            rne(&r, qr, vr, ar, ref);
            rne_tau_d(&r, ar, ref, ref_d);
            scale = torque_scale(&r, qr, vr, ar, ref);
            for (i = 0; i < 3; i++) {
                ck_assert_msg(
                    close_enough(tau[3 * row + i], ref[i], 1e-10, scale) &&
                        close_enough(tau_only[3 * row + i], ref[i], 1e-10,
                                     scale),
                    "tau[%d] = %.17g, RNE %.17g (scale %g) for %s q=%s qd=%s "
                    "qdd=%s",
                    i, tau[3 * row + i], ref[i], scale,
                    robot_str(&r, rb, sizeof rb), vec3_str(qr, sq, sizeof sq),
                    vec3_str(vr, sv, sizeof sv), vec3_str(ar, sa, sizeof sa));
                ck_assert_msg(
                    close_enough(tau_d[3 * row + i], ref_d[i], 1e-10, scale) &&
                        close_enough(tau_d_only[3 * row + i], ref_d[i], 1e-10,
                                     scale),
                    "tau_d[%d] = %.17g, RNE %.17g (scale %g) for %s q=%s "
                    "qd=%s qdd=%s",
                    i, tau_d[3 * row + i], ref_d[i], scale,
                    robot_str(&r, rb, sizeof rb), vec3_str(qr, sq, sizeof sq),
                    vec3_str(vr, sv, sizeof sv), vec3_str(ar, sa, sizeof sa));
            }
        }
    }
}
END_TEST

/* h(q, qd) alone (qdd = 0) and D qdd alone (qd = 0), so neither part can hide
 * behind the other. */
START_TEST(test_dynamics_split)
{
    int k, i;
    rng_seed(0x6A64742D64796E32ULL);
    for (k = 0; k < 500; k++) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], zero[3] = {0.0, 0.0, 0.0};
        double tau[3], tau_d[3], ref[3], ref_d[3], scale;
        char rb[160], sq[80];
        random_robot(&r);
        random_state(q, qd, qdd);

        /* velocity terms only: tau == tau_d == h */
        ck_assert_int_eq(jdt_dynamics(&r, 1, q, qd, zero, tau, tau_d, NULL),
                         0);
        rne(&r, q, qd, zero, ref);
        scale = torque_scale(&r, q, qd, zero, ref);
        for (i = 0; i < 3; i++)
            ck_assert_msg(close_enough(tau[i], ref[i], 1e-10, scale) &&
                              close_enough(tau_d[i], ref[i], 1e-10, scale),
                          "h[%d] = %.17g / %.17g, RNE %.17g for %s q=%s", i,
                          tau[i], tau_d[i], ref[i],
                          robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));

        /* inertial terms only */
        ck_assert_int_eq(jdt_dynamics(&r, 1, q, zero, qdd, tau, tau_d, NULL),
                         0);
        rne(&r, q, zero, qdd, ref);
        rne_tau_d(&r, qdd, ref, ref_d);
        scale = torque_scale(&r, q, zero, qdd, ref);
        for (i = 0; i < 3; i++)
            ck_assert_msg(close_enough(tau[i], ref[i], 1e-10, scale) &&
                              close_enough(tau_d[i], ref_d[i], 1e-10, scale),
                          "D qdd [%d] = %.17g (tau_d %.17g), RNE %.17g (%.17g) "
                          "for %s q=%s",
                          i, tau[i], tau_d[i], ref[i], ref_d[i],
                          robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));
    }
}
END_TEST

START_TEST(test_inertia)
{
    int k, i;
    rng_seed(0x6A64742D696E6572ULL);
    for (k = 0; k < 1000; k++) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], D[9], Dq1[9], ref[9], dmax = 0.0;
        jdt_error err;
        int rc;
        char rb[160], sq[80];
        random_robot(&r);
        random_state(q, qd, qdd);
        rc = jdt_inertia(&r, q, D, &err);
        ck_assert_msg(rc == 0, "jdt_inertia: %d (%s)", rc, err.message);
        rne_inertia(&r, q, ref);
        for (i = 0; i < 9; i++)
            dmax = fmax(dmax, fabs(ref[i]));
        for (i = 0; i < 9; i++)
            ck_assert_msg(close_enough(D[i], ref[i], 1e-10, dmax),
                          "D[%d][%d] = %.17g, RNE %.17g for %s q=%s", i / 3,
                          i % 3, D[i], ref[i], robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));
        /* symmetric and independent of q1 */
        ck_assert(close_enough(D[1], D[3], 1e-13, dmax));
        ck_assert(close_enough(D[2], D[6], 1e-13, dmax));
        ck_assert(close_enough(D[5], D[7], 1e-13, dmax));
        q[0] = rng_range(-PI, PI);
        ck_assert_int_eq(jdt_inertia(&r, q, Dq1, NULL), 0);
        for (i = 0; i < 9; i++)
            ck_assert(close_enough(Dq1[i], D[i], 1e-13, dmax));
    }
}
END_TEST

START_TEST(test_constant_inertia)
{
    int k, i;
    rng_seed(0x6A64742D64686174ULL);
    for (k = 0; k < 500; k++) {
        jdt_robot r;
        double Dhat[3], grid[3], paper[3];
        jdt_error err;
        int rc;
        char rb[160];
        random_robot(&r);
        rc = jdt_constant_inertia(&r, Dhat, &err);
        ck_assert_msg(rc == 0, "jdt_constant_inertia: %d (%s)", rc,
                      err.message);
        grid_dhat(&r, rng_range(-PI, PI), grid);
        paper_dhat(&r, paper);
        for (i = 0; i < 3; i++) {
            /* the two oracles agree with each other ... */
            ck_assert_msg(close_enough(grid[i], paper[i], 1e-12, 0.0),
                          "oracle: grid mean %.17g vs paper %.17g (Dhat%d%d) "
                          "for %s",
                          grid[i], paper[i], i + 1, i + 1,
                          robot_str(&r, rb, sizeof rb));
            /* ... and with the library */
            ck_assert_msg(close_enough(Dhat[i], grid[i], 1e-12, 0.0) &&
                              close_enough(Dhat[i], paper[i], 1e-12, 0.0),
                          "Dhat%d%d = %.17g, grid mean %.17g, paper %.17g "
                          "for %s",
                          i + 1, i + 1, Dhat[i], grid[i], paper[i],
                          robot_str(&r, rb, sizeof rb));
        }
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* lagrangian                                                                */
/* ------------------------------------------------------------------------ */

/*
 * Tolerance: the central differences have truncation error h^2/6 times a
 * third derivative.  Along the trajectory each derivative brings a factor of
 * at most max|w| <= 15 rad/s (or qdd/w), so with h = 1e-5 the truncation is
 * about h^2 w^2 ~ 2e-8 of the torque scale; rounding is ~eps T / h, with the
 * kinetic energy T at most ~w times the torque scale, ~2e-10 of it.
 * 1e-6 of torque_scale() leaves more than an order of magnitude of margin,
 * while any wrong term in the model is O(1) of that scale.
 */
START_TEST(test_lagrangian)
{
    int k, i;
    rng_seed(0x6A64742D6C616772ULL);
    for (k = 0; k < 300; k++) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], tau[3], ref[3], rne_tau[3], scale;
        char rb[160], sq[80], sv[80], sa[80];
        random_robot(&r);
        random_state(q, qd, qdd);
        ck_assert_int_eq(jdt_dynamics(&r, 1, q, qd, qdd, tau, NULL, NULL), 0);
        lagrange_tau(&r, q, qd, qdd, 1e-5, ref);
        rne(&r, q, qd, qdd, rne_tau);
        scale = torque_scale(&r, q, qd, qdd, rne_tau);
        for (i = 0; i < 3; i++) {
            ck_assert_msg(close_enough(tau[i], ref[i], 1e-6, scale),
                          "tau[%d] = %.17g, Lagrangian FD %.17g (scale %g) "
                          "for %s q=%s qd=%s qdd=%s",
                          i, tau[i], ref[i], scale,
                          robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq),
                          vec3_str(qd, sv, sizeof sv),
                          vec3_str(qdd, sa, sizeof sa));
            /* the two oracles agree as well */
            ck_assert(close_enough(rne_tau[i], ref[i], 1e-6, scale));
        }
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* kinematics                                                                */
/* ------------------------------------------------------------------------ */

START_TEST(test_fk)
{
    int k, i;
    rng_seed(0x6A64742D666B3031ULL);
    for (k = 0; k < 1000; k++) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], tip[2], ref[2], L;
        jdt_error err;
        int rc;
        char rb[160], sq[80];
        random_robot(&r);
        random_state(q, qd, qdd);
        L = r.length[0] + r.length[1] + r.length[2];
        rc = jdt_fk(&r, q, tip, &err);
        ck_assert_msg(rc == 0, "jdt_fk: %d (%s)", rc, err.message);
        my_fk(&r, q, ref);
        for (i = 0; i < 2; i++)
            ck_assert_msg(close_enough(tip[i], ref[i], 1e-12, L),
                          "tip[%d] = %.17g, expected %.17g for %s q=%s", i,
                          tip[i], ref[i], robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));
    }
}
END_TEST

/*
 * Tolerances.  J vs central differences of FK, step h = 1e-5: truncation
 * h^2/6 |FK'''| <= h^2 L / 6 ~ 2e-11 L, rounding ~ eps L / h ~ 2e-11 L; the
 * check uses 1e-8 L.  Jdot*qd vs central differences of g(e) = J(q + qd e) qd
 * with step h = 1e-5 / W, W = max(1, max|w_k|): each e-derivative brings a
 * factor <= W, so truncation ~ h^2 L W^4 / 6 ~ 2e-11 L W^2 and rounding
 * ~ eps L W / h ~ 2e-11 L W^2; the check uses 1e-8 L W^2.
 */
START_TEST(test_jacobian)
{
    int k, i, j;
    rng_seed(0x6A64742D6A61636FULL);
    for (k = 0; k < 1000; k++) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], phi[3], om[3];
        double J[6], Jd[2], Jonly[6], Jdonly[2], Jref[6], Jdref[2];
        double L, W, h;
        jdt_error err;
        int rc;
        char rb[160], sq[80], sv[80];
        random_robot(&r);
        random_state(q, qd, qdd);
        absolute(q, qd, phi, om);
        L = r.length[0] + r.length[1] + r.length[2];
        W = fmax(1.0, maxabs3(om));

        rc = jdt_jacobian(&r, q, qd, J, Jd, &err);
        ck_assert_msg(rc == 0, "jdt_jacobian: %d (%s)", rc, err.message);
        ck_assert_int_eq(jdt_jacobian(&r, q, qd, Jonly, NULL, NULL), 0);
        ck_assert_int_eq(jdt_jacobian(&r, q, qd, NULL, Jdonly, NULL), 0);

        /* analytic forms */
        my_jacobian(&r, q, Jref);
        my_jdot_qd(&r, q, qd, Jdref);
        for (i = 0; i < 6; i++)
            ck_assert_msg(close_enough(J[i], Jref[i], 1e-12, L) &&
                              close_enough(Jonly[i], Jref[i], 1e-12, L),
                          "J[%d][%d] = %.17g, expected %.17g for %s q=%s",
                          i / 3, i % 3, J[i], Jref[i],
                          robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));
        for (i = 0; i < 2; i++)
            ck_assert_msg(close_enough(Jd[i], Jdref[i], 1e-12, L * W * W) &&
                              close_enough(Jdonly[i], Jdref[i], 1e-12,
                                           L * W * W),
                          "Jdot*qd[%d] = %.17g, expected %.17g for %s q=%s "
                          "qd=%s",
                          i, Jd[i], Jdref[i], robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq),
                          vec3_str(qd, sv, sizeof sv));

        /* J vs central differences of the test's FK */
        h = 1e-5;
        for (j = 0; j < 3; j++) {
            double qp[3], qm[3], tp[2], tm[2];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            qp[j] += h;
            qm[j] -= h;
            my_fk(&r, qp, tp);
            my_fk(&r, qm, tm);
            for (i = 0; i < 2; i++) {
                double fd = (tp[i] - tm[i]) / (2.0 * h);
                ck_assert_msg(fabs(J[3 * i + j] - fd) <= 1e-8 * L,
                              "J[%d][%d] = %.17g, FD of FK %.17g for %s q=%s",
                              i, j, J[3 * i + j], fd,
                              robot_str(&r, rb, sizeof rb),
                              vec3_str(q, sq, sizeof sq));
            }
        }

        /* Jdot*qd vs central differences of J(q + qd e) qd along qd */
        h = 1e-5 / W;
        {
            double qp[3], qm[3], Jp[6], Jm[6];
            for (j = 0; j < 3; j++) {
                qp[j] = q[j] + h * qd[j];
                qm[j] = q[j] - h * qd[j];
            }
            my_jacobian(&r, qp, Jp);
            my_jacobian(&r, qm, Jm);
            for (i = 0; i < 2; i++) {
                double fd = 0.0;
                for (j = 0; j < 3; j++)
                    fd += (Jp[3 * i + j] - Jm[3 * i + j]) * qd[j];
                fd /= 2.0 * h;
                ck_assert_msg(fabs(Jd[i] - fd) <= 1e-8 * L * W * W,
                              "Jdot*qd[%d] = %.17g, FD of J %.17g for %s q=%s "
                              "qd=%s",
                              i, Jd[i], fd, robot_str(&r, rb, sizeof rb),
                              vec3_str(q, sq, sizeof sq),
                              vec3_str(qd, sv, sizeof sv));
            }
        }
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* ik                                                                        */
/* ------------------------------------------------------------------------ */

/*
 * States keep |sin psi| >= 0.1 and rho >= 0.05 m, so (theta1, theta2) is
 * well conditioned: rounding of a few ulps of L^2 in cos(psi) moves psi by
 * at most ~eps L^2 / (l1 rho |sin psi|) ~ 1e-12, far inside the 1e-9 used.
 */
START_TEST(test_ik_roundtrip)
{
    int k = 0, tries = 0, i;
    rng_seed(0x6A64742D696B3031ULL);
    while (k < 1000) {
        jdt_robot r;
        double q[3], qd[3], qdd[3], tip[2], out[3], back[2], rho, beta, s, L;
        int elbow, rc;
        jdt_error err;
        char rb[160], sq[80];
        ck_assert(++tries < 100000);
        random_robot(&r);
        random_state(q, qd, qdd);
        virtual_link(&r, q[2], &rho, &beta);
        s = sin(q[1] + beta);
        if (fabs(s) < 0.1 || rho < 0.05)
            continue;
        k++;
        elbow = s > 0.0 ? 1 : -1;
        L = r.length[0] + r.length[1] + r.length[2];
        my_fk(&r, q, tip);
        rc = jdt_ik(&r, tip, q[2], elbow, out, &err);
        ck_assert_msg(rc == 0, "jdt_ik: %d (%s) for %s q=%s", rc, err.message,
                      robot_str(&r, rb, sizeof rb),
                      vec3_str(q, sq, sizeof sq));
        my_fk(&r, out, back);
        for (i = 0; i < 2; i++)
            ck_assert_msg(close_enough(back[i], tip[i], 1e-12, L),
                          "FK(ik)[%d] = %.17g, tip %.17g for %s q=%s", i,
                          back[i], tip[i], robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq));
        for (i = 0; i < 3; i++)
            ck_assert_msg(fabs(angle_diff(out[i], q[i])) <= 1e-9,
                          "ik q[%d] = %.17g, expected %.17g (mod 2 pi) for %s "
                          "q=%s elbow %d",
                          i, out[i], q[i], robot_str(&r, rb, sizeof rb),
                          vec3_str(q, sq, sizeof sq), elbow);
        /* documented ranges */
        for (i = 0; i < 2; i++)
            ck_assert_msg(out[i] > -PI - 1e-15 && out[i] <= PI + 1e-15,
                          "ik q[%d] = %.17g outside (-pi, pi]", i, out[i]);
        ck_assert(out[2] == q[2] || fabs(angle_diff(out[2], q[2])) <= 1e-15);
    }
}
END_TEST

START_TEST(test_ik_infeasible)
{
    int k, e;
    rng_seed(0x6A64742D696B3032ULL);
    for (k = 0; k < 500; k++) {
        jdt_robot r;
        double tip[2], out[3], a, rad, theta3, rho, beta, L;
        int rc;
        jdt_error err;
        char rb[160];
        random_robot(&r);
        L = r.length[0] + r.length[1] + r.length[2];
        a = rng_range(-PI, PI);
        theta3 = rng_range(-PI, PI);
        virtual_link(&r, theta3, &rho, &beta);

        /* beyond the whole arm */
        rad = L * rng_range(1.001, 2.0);
        tip[0] = rad * cos(a);
        tip[1] = rad * sin(a);
        for (e = -1; e <= 1; e += 2) {
            rc = jdt_ik(&r, tip, theta3, e, out, &err);
            ck_assert_msg(rc == JDT_E_INFEASIBLE,
                          "jdt_ik beyond reach |tip| = %.17g > %.17g: %d for "
                          "%s",
                          rad, L, rc, robot_str(&r, rb, sizeof rb));
            ck_assert_int_eq(err.code, JDT_E_INFEASIBLE);
        }

        /* beyond reach for this theta3 only: |tip| > l1 + rho */
        rad = (r.length[0] + rho) * 1.001;
        tip[0] = rad * cos(a);
        tip[1] = rad * sin(a);
        ck_assert_msg(jdt_ik(&r, tip, theta3, 1, out, NULL) ==
                          JDT_E_INFEASIBLE,
                      "jdt_ik: |tip| = %.17g > l1 + rho = %.17g accepted for "
                      "%s theta3 = %.17g",
                      rad, r.length[0] + rho, robot_str(&r, rb, sizeof rb),
                      theta3);

        /* inside the inner hole for this theta3: |tip| < |l1 - rho| */
        if (fabs(r.length[0] - rho) > 0.01) {
            rad = fabs(r.length[0] - rho) * 0.99;
            tip[0] = rad * cos(a);
            tip[1] = rad * sin(a);
            ck_assert_msg(jdt_ik(&r, tip, theta3, -1, out, NULL) ==
                              JDT_E_INFEASIBLE,
                          "jdt_ik: |tip| = %.17g < |l1 - rho| = %.17g "
                          "accepted for %s theta3 = %.17g",
                          rad, fabs(r.length[0] - rho),
                          robot_str(&r, rb, sizeof rb), theta3);
        }

        /* an invalid elbow is an argument error, even for a good tip */
        tip[0] = r.length[0] + rho * cos(1.0);
        tip[1] = rho * sin(1.0);
        ck_assert_int_eq(jdt_ik(&r, tip, theta3, 0, out, NULL), JDT_E_ELBOW);
        ck_assert_int_eq(jdt_ik(&r, tip, theta3, 2, out, NULL), JDT_E_ELBOW);
    }
}
END_TEST

/* ------------------------------------------------------------------------ */
/* resolve                                                                   */
/* ------------------------------------------------------------------------ */

/* Closed-form time profile: s(u), ds/du, d2s/du2. */
static void profile(int kind, double u, double s[3])
{
    if (kind == JDT_PROFILE_QUINTIC) {
        s[0] = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        s[1] = 30.0 * u * u * (1.0 - 2.0 * u + u * u);
        s[2] = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u);
    } else {
        s[0] = u * u * (3.0 - 2.0 * u);
        s[1] = 6.0 * u * (1.0 - u);
        s[2] = 6.0 - 12.0 * u;
    }
}

static void my_path(const jdt_path *p, double t, double x[2], double xd[2],
                    double xdd[2])
{
    double T = p->duration, u, s[3];
    int i;
    t = fmin(fmax(t, 0.0), T);
    u = t / T;
    profile(p->profile, u, s);
    for (i = 0; i < 2; i++) {
        double d = p->end[i] - p->start[i];
        x[i] = p->start[i] + s[0] * d;
        xd[i] = s[1] * d / T;
        xdd[i] = s[2] * d / (T * T);
    }
}

START_TEST(test_path_eval)
{
    jdt_problem pb;
    int prof, k, i;
    rng_seed(0x6A64742D70617468ULL);
    ck_assert_int_eq(jdt_problem_preset(&pb, "paper", NULL), 0);
    ck_assert_int_eq(pb.path.profile, JDT_PROFILE_QUINTIC);
    for (prof = 0; prof < 2; prof++) {
        jdt_path path = pb.path;
        double T = path.duration;
        path.profile = prof;
        for (k = 0; k < 400; k++) {
            double t = k < 2 ? (k == 0 ? -1.0 : T + 1.0)
                             : rng_range(0.0, T);
            double x[2], xd[2], xdd[2], rx[2], rxd[2], rxdd[2], L;
            jdt_error err;
            int rc = jdt_path_eval(&path, t, x, xd, xdd, &err);
            ck_assert_msg(rc == 0, "jdt_path_eval: %d (%s)", rc, err.message);
            my_path(&path, t, rx, rxd, rxdd);
            L = hypot(path.end[0] - path.start[0],
                      path.end[1] - path.start[1]);
            for (i = 0; i < 2; i++) {
                ck_assert_msg(close_enough(x[i], rx[i], 1e-12, L),
                              "profile %d t=%.17g: x[%d] = %.17g, expected "
                              "%.17g",
                              prof, t, i, x[i], rx[i]);
                ck_assert_msg(close_enough(xd[i], rxd[i], 1e-12, L / T),
                              "profile %d t=%.17g: xd[%d] = %.17g, expected "
                              "%.17g",
                              prof, t, i, xd[i], rxd[i]);
                ck_assert_msg(close_enough(xdd[i], rxdd[i], 1e-12, L / (T * T)),
                              "profile %d t=%.17g: xdd[%d] = %.17g, expected "
                              "%.17g",
                              prof, t, i, xdd[i], rxdd[i]);
            }
        }
    }
}
END_TEST

/*
 * Expected verdict of jdt_resolve at (t, theta3) from the test's own IK and
 * a1: 0 feasible, 1 infeasible, -1 too close to a threshold to call (within
 * a relative 1e-9).  Where the tip is reachable (|cos psi| < 1 - 1e-9), q
 * receives the test's IK solution.
 */
static int my_verdict(const jdt_problem *p, const double x[2], double theta3,
                      double q[3])
{
    const double m = 1e-9;
    const jdt_robot *r = &p->robot;
    double c = virtual_cos_psi(r, x, theta3), s, d1[3], D[9], a1;
    int j;
    if (fabs(c) > 1.0 + m)
        return 1;
    if (fabs(c) >= 1.0 - m)
        return -1;
    my_ik(r, x, theta3, p->elbow, q);
    s = fabs(my_sin_psi(r, q));
    my_ddtheta1(r, q, d1);
    rne_inertia(r, q, D);
    a1 = 0.0;
    for (j = 0; j < 3; j++)
        a1 += D[6 + j] * d1[j];
    a1 = fabs(a1);
    if (s < p->sing_min * (1.0 - m) || a1 < p->a1_min * (1.0 - m))
        return 1;
    if (s > p->sing_min * (1.0 + m) && a1 > p->a1_min * (1.0 + m))
        return 0;
    return -1;
}

/* All pointwise checks (a), (b), (c), (d) of one resolved state. */
static void check_resolved(const jdt_problem *p, double t, double theta3,
                           double dtheta3, const jdt_resolved *o,
                           const double *myq)
{
    static const double alphas[4] = {-17.0, 0.0, 2.5, 40.0};
    const jdt_robot *r = &p->robot;
    double x[2], xd[2], xdd[2], tip[2], J[6], Jd[2], L;
    int i, j, a;
    char st[160];

    snprintf(st, sizeof st, "t=%.17g theta3=%.17g dtheta3=%.17g elbow %d", t,
             theta3, dtheta3, p->elbow);
    ck_assert_int_eq(jdt_path_eval(&p->path, t, x, xd, xdd, NULL), 0);
    L = r->length[0] + r->length[1] + r->length[2];

    /* the independent joint passes through; theta agrees with own IK */
    ck_assert_msg(o->theta[2] == theta3 && o->dtheta[2] == dtheta3,
                  "theta3/dtheta3 = %.17g/%.17g at %s", o->theta[2],
                  o->dtheta[2], st);
    for (i = 0; myq && i < 3; i++)
        ck_assert_msg(fabs(angle_diff(o->theta[i], myq[i])) <= 1e-9,
                      "theta[%d] = %.17g, own IK %.17g at %s", i, o->theta[i],
                      myq[i], st);
    ck_assert_msg(close_enough(o->sin_psi, my_sin_psi(r, o->theta), 1e-12,
                               0.0) &&
                      o->sin_psi * p->elbow > 0.0 &&
                      fabs(o->sin_psi) >= p->sing_min,
                  "sin_psi = %.17g (own %.17g, elbow %d, min %g) at %s",
                  o->sin_psi, my_sin_psi(r, o->theta), p->elbow, p->sing_min,
                  st);
    ck_assert_msg(fabs(o->a1) >= p->a1_min, "|a1| = %.17g < a1_min %g at %s",
                  o->a1, p->a1_min, st);

    /* (a) FK(theta) and tip equal the path point */
    my_fk(r, o->theta, tip);
    for (i = 0; i < 2; i++)
        ck_assert_msg(close_enough(tip[i], x[i], 1e-12, L) &&
                          close_enough(o->tip[i], x[i], 1e-12, L),
                      "FK(theta)[%d] = %.17g, out.tip %.17g, path %.17g at %s",
                      i, tip[i], o->tip[i], x[i], st);

    /* (b) J dtheta = xd; scale: the largest term of the product */
    my_jacobian(r, o->theta, J);
    my_jdot_qd(r, o->theta, o->dtheta, Jd);
    for (i = 0; i < 2; i++) {
        double v = 0.0, sc = 0.0;
        for (j = 0; j < 3; j++) {
            v += J[3 * i + j] * o->dtheta[j];
            sc += fabs(J[3 * i + j] * o->dtheta[j]);
        }
        ck_assert_msg(close_enough(v, xd[i], 1e-10, sc),
                      "(J dtheta)[%d] = %.17g, path xd %.17g at %s", i, v,
                      xd[i], st);
    }

    /* (c) ddtheta(alpha) has ddtheta3 = alpha and J ddtheta + Jdot qd = xdd */
    for (a = 0; a < 4; a++) {
        double al = alphas[a], dd[3], tau[3], tau_d[3], scale;
        for (j = 0; j < 3; j++)
            dd[j] = o->ddtheta0[j] + o->ddtheta1[j] * al;
        ck_assert_msg(close_enough(dd[2], al, 1e-12, 0.0),
                      "ddtheta3(alpha=%g) = %.17g at %s", al, dd[2], st);
        for (i = 0; i < 2; i++) {
            double v = Jd[i], sc = fabs(Jd[i]) + fabs(xdd[i]);
            for (j = 0; j < 3; j++) {
                v += J[3 * i + j] * dd[j];
                sc += fabs(J[3 * i + j] * dd[j]);
            }
            ck_assert_msg(close_enough(v, xdd[i], 1e-10, sc),
                          "(J ddtheta + Jdot qd)[%d] = %.17g, path xdd %.17g "
                          "(alpha %g) at %s",
                          i, v, xdd[i], al, st);
        }

        /* (d) torques against the test's RNE at (theta, dtheta, ddtheta) */
        rne(r, o->theta, o->dtheta, dd, tau);
        rne_tau_d(r, dd, tau, tau_d);
        scale = torque_scale(r, o->theta, o->dtheta, dd, tau);
        ck_assert_msg(close_enough(o->a0 + o->a1 * al, tau[2], 1e-10, scale),
                      "a0 + a1 alpha = %.17g, RNE tau3 %.17g (alpha %g) at %s",
                      o->a0 + o->a1 * al, tau[2], al, st);
        for (i = 0; i < 3; i++) {
            double tl = o->tau0[i] + o->tau1[i] * al;
            double tdl = o->tau_d0[i] + o->tau_d1[i] * al;
            ck_assert_msg(close_enough(tl, tau[i], 1e-10, scale),
                          "tau0 + tau1 alpha [%d] = %.17g, RNE %.17g (alpha "
                          "%g) at %s",
                          i, tl, tau[i], al, st);
            ck_assert_msg(close_enough(tdl, tau_d[i], 1e-10, scale),
                          "tau_d0 + tau_d1 alpha [%d] = %.17g, RNE %.17g "
                          "(alpha %g) at %s",
                          i, tdl, tau_d[i], al, st);
        }
    }
    ck_assert(o->a0 == o->tau0[2] && o->a1 == o->tau1[2]);
}

/*
 * Central differences of the resolved motion along theta3(s) = theta3 +
 * dtheta3 s + alpha s^2 / 2 at s = +-h: v[i] ~ dtheta_i, acc[i] ~ ddtheta_i
 * (i = 0, 1).  Returns 0 if both ends resolve.
 */
static int resolve_differences(const jdt_problem *p, double t, double theta3,
                               double dtheta3, double alpha, double h,
                               double v[2], double acc[2])
{
    jdt_resolved op, om;
    int i;
    if (jdt_resolve(p, t + h, theta3 + dtheta3 * h + 0.5 * alpha * h * h,
                    dtheta3 + alpha * h, &op, NULL) != 0 ||
        jdt_resolve(p, t - h, theta3 - dtheta3 * h + 0.5 * alpha * h * h,
                    dtheta3 - alpha * h, &om, NULL) != 0)
        return -1;
    for (i = 0; i < 2; i++) {
        v[i] = angle_diff(op.theta[i], om.theta[i]) / (2.0 * h);
        acc[i] = (op.dtheta[i] - om.dtheta[i]) / (2.0 * h);
    }
    return 0;
}

/*
 * (b, c by differences) Compare dtheta and ddtheta0 + ddtheta1 alpha with
 * differences of theta and dtheta resolved along the trajectory above.  The
 * references difference the library's resolved positions and velocities
 * only, never its derivative formulas.
 * Step: the motion changes on the time scale tau = min(1/W, |sin psi| /
 * |dpsi/dt|), W = max(1, |dtheta|, sqrt|ddtheta|): near the sing_min
 * boundary psi sweeps through its singular value within ~1 ms and ddtheta
 * reaches ~1e4 rad/s^2 (a fixed h = 1e-5 was seen to leave a truncation error
 * of 1e-3 relative that shrank exactly as h^2, not a library error).  With
 * h = 3e-3 tau and one Richardson step, (4 D(h/2) - D(h)) / 3, the truncation
 * is O((h/tau)^4) ~ 1e-10 relative, and rounding of the resolved angles,
 * ~eps / |sin psi|, contributes ~1e-16 / (|sin psi| h) <= ~1e-9 relative.
 * Tolerance 1e-6 of max(1, |value|, |dtheta|) leaves wide margin and still
 * catches any error in the resolution formulas.
 */
static void check_differences(const jdt_problem *p, double t, double theta3,
                              double dtheta3, const jdt_resolved *o)
{
    static const double alphas[2] = {0.0, 7.0};
    const jdt_robot *r = &p->robot;
    double rho, beta, dbeta, psidot, W, tau, h;
    int a, i;
    char st[160];

    virtual_link(r, o->theta[2], &rho, &beta);
    /* d beta / d theta3 = l3 (l3 + l2 cos theta3) / rho^2 */
    dbeta = r->length[2] * (r->length[2] + r->length[1] * cos(o->theta[2])) /
            (rho * rho);
    psidot = o->dtheta[1] + dbeta * o->dtheta[2];
    W = fmax(1.0, maxabs3(o->dtheta));
    for (i = 0; i < 3; i++)
        W = fmax(W, sqrt(fabs(o->ddtheta0[i]) + fabs(o->ddtheta1[i]) * 7.0));
    tau = 1.0 / W;
    if (fabs(psidot) > 0.0)
        tau = fmin(tau, fabs(o->sin_psi) / fabs(psidot));
    h = 3e-3 * tau;
    if (t - h < 0.0 || t + h > p->path.duration)
        return;
    snprintf(st, sizeof st, "t=%.17g theta3=%.17g dtheta3=%.17g elbow %d", t,
             theta3, dtheta3, p->elbow);
    for (a = 0; a < 2; a++) {
        double al = alphas[a], v1[2], acc1[2], v2[2], acc2[2];
        if (resolve_differences(p, t, theta3, dtheta3, al, h, v1, acc1) ||
            resolve_differences(p, t, theta3, dtheta3, al, 0.5 * h, v2, acc2))
            continue;
        for (i = 0; i < 2; i++) {
            double v = (4.0 * v2[i] - v1[i]) / 3.0;
            double acc = (4.0 * acc2[i] - acc1[i]) / 3.0;
            double dd = o->ddtheta0[i] + o->ddtheta1[i] * al;
            ck_assert_msg(close_enough(o->dtheta[i], v, 1e-6, 0.0),
                          "dtheta[%d] = %.17g, FD of theta %.17g at %s", i,
                          o->dtheta[i], v, st);
            ck_assert_msg(close_enough(dd, acc, 1e-6, fabs(o->dtheta[i])),
                          "ddtheta[%d](alpha %g) = %.17g, FD of dtheta %.17g "
                          "at %s",
                          i, al, dd, acc, st);
        }
    }
}

static void resolve_sweep(int flip, int min_ok)
{
    jdt_problem p;
    jdt_error err;
    int k, ok = 0, bad = 0;
    ck_assert_int_eq(jdt_problem_preset(&p, "paper", &err), 0);
    if (flip)
        p.elbow = -p.elbow;
    for (k = 0; k < 3000; k++) {
        double t = rng_range(0.0, p.path.duration);
        double theta3 = rng_range(-1.2, 1.2);
        double dtheta3 = rng_range(-3.0, 3.0);
        double x[2], myq[3] = {0.0, 0.0, 0.0};
        jdt_resolved out;
        int rc, expect;
        memset(&out, 0, sizeof out);
        rc = jdt_resolve(&p, t, theta3, dtheta3, &out, &err);
        ck_assert_int_eq(jdt_path_eval(&p.path, t, x, NULL, NULL, NULL), 0);
        expect = my_verdict(&p, x, theta3, myq);
        ck_assert_msg(rc == 0 || rc == JDT_E_INFEASIBLE,
                      "jdt_resolve: %d (%s) at t=%.17g theta3=%.17g", rc,
                      err.message, t, theta3);
        if (expect >= 0)
            ck_assert_msg((rc == 0) == (expect == 0),
                          "jdt_resolve returned %d, own verdict %s at t=%.17g "
                          "theta3=%.17g dtheta3=%.17g elbow %d",
                          rc, expect ? "infeasible" : "feasible", t, theta3,
                          dtheta3, p.elbow);
        if (rc != 0) {
            bad++;
            continue;
        }
        ok++;
        check_resolved(&p, t, theta3, dtheta3, &out, expect == 0 ? myq : NULL);
        check_differences(&p, t, theta3, dtheta3, &out);
    }
    ck_assert_msg(ok >= min_ok, "only %d feasible states (%d infeasible)", ok,
                  bad);
}

START_TEST(test_resolve)
{
    rng_seed(0x6A64742D7265736FULL);
    resolve_sweep(0, 300);
}
END_TEST

START_TEST(test_resolve_other_elbow)
{
    rng_seed(0x6A64742D72657332ULL);
    resolve_sweep(1, 0);
}
END_TEST

/* ------------------------------------------------------------------------ */

static Suite *model_suite(void)
{
    Suite *s = suite_create("model");
    TCase *tc;

    tc = tcase_create("dynamics");
    tcase_add_test(tc, test_dynamics_rne);
    tcase_add_test(tc, test_dynamics_split);
    tcase_add_test(tc, test_inertia);
    tcase_add_test(tc, test_constant_inertia);
    suite_add_tcase(s, tc);

    tc = tcase_create("lagrangian");
    tcase_add_test(tc, test_lagrangian);
    suite_add_tcase(s, tc);

    tc = tcase_create("kinematics");
    tcase_add_test(tc, test_fk);
    tcase_add_test(tc, test_jacobian);
    suite_add_tcase(s, tc);

    tc = tcase_create("ik");
    tcase_add_test(tc, test_ik_roundtrip);
    tcase_add_test(tc, test_ik_infeasible);
    suite_add_tcase(s, tc);

    tc = tcase_create("resolve");
    tcase_add_test(tc, test_path_eval);
    tcase_add_test(tc, test_resolve);
    tcase_add_test(tc, test_resolve_other_elbow);
    suite_add_tcase(s, tc);

    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(model_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
