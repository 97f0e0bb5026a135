/* jdt-control - closed-loop simulation of an independent-joint controller
 * tracking a reference motion of the 3R arm on the full dynamics.
 *
 * The reference (--reference) is one of
 *   dp     the policy's traced motion (default): between stages joint 3
 *          moves with its constant ddtheta3, joints 1 and 2 follow from the
 *          redundancy resolution at each instant (jdt_resolve);
 *   pinv   the minimum-norm joint velocity qd = J^+ xd (pseudo-inverse),
 *          J^+ = J^T (J J^T)^-1.  theta3 obeys dtheta3 = (J^+ xd)_3 at
 *          (t, theta3), integrated by RK4; joints 1 and 2 come from the
 *          redundancy resolution, so the tip stays on the line.  The
 *          acceleration is the exact time derivative of J^+ xd:
 *              qdd = J^+ (xdd - Jdot qd) + (I - J^+ J) Jdot^T y,
 *              y = (J J^T)^-1 xd,
 *          with Jdot v = (Q(qd + v) - Q(qd - v)) / 4, Q(w) = Jdot(q, w) w
 *          (jdt_jacobian): Jdot(q, qd) v is the symmetric second derivative
 *          of the tip, so the polarisation is exact;
 *   local  the local minimum of P1 = |tau_d|^2 at each instant: with
 *          tau_d = tau_d0 + tau_d1 alpha (jdt_resolve, alpha = ddtheta3),
 *              alpha* = -(tau_d0 . tau_d1) / (tau_d1 . tau_d1),
 *          and (theta3, dtheta3) integrated by RK4 from the problem's start
 *          state (at rest, as the DP);
 *   local-p2  the same for P2 = |tau|^2 (local torque minimisation).
 * For pinv and the local laws the policy gives only its problem (robot,
 * path, start theta3 and dtheta3, thresholds); the references are
 * integrated with step period / substeps and may be repeated back and
 * forth along the line (--legs).  "feasible": the reference exists over
 * the whole motion (finite, IK, |sin psi| >= sing_min; the DP's a1_min, a
 * condition on tau3 as the control, does not apply).  "bounded": feasible
 * and every |dtheta_i| within the policy grid's dtheta3 limit (the rates
 * the DP allows).  "in_grid": (theta3, dtheta3) stays in the policy's grid
 * box.  If the reference fails, it is not tracked (tracking errors null).
 *
 * Each joint has its own PD loop with the constant inertia Dhat_ii
 * (eqs 6-8):
 *     tau_i = Dhat_ii (ff * ddtheta_ref_i + kp e_i + kd de_i),
 *     kp = wn^2, kd = 2 zeta wn,
 * clipped to the actuator limits; the joint disturbance torque is what the
 * loops do not see.  With --feedback (dp only), joint 3 takes the policy's
 * tau3 at the measured (theta3, dtheta3) (jdt_policy_query) and joints 1
 * and 2 track the references the query gives for that measured state;
 * where the query fails (state off the grid or infeasible) joint 3 falls
 * back to PD on the nominal motion for that period ("query_fallbacks").
 * --feedback-accel is the same, except that joint 3 realises the policy's
 * acceleration ddtheta3 at the measured state with its own decoupled
 * model, tau3 = Dhat_33 ddtheta3, instead of applying the policy's tau3
 * (which assumes joints 1 and 2 move exactly as the redundancy resolution
 * says).  The
 * plant is D(q) qdd + h(q, qd) = tau (jdt_inertia, jdt_dynamics), with
 * masses scaled by --mass-error, integrated by RK4 with the torque held
 * over each control period.  --ideal replaces the loops by computed torque
 * with the exact model (a check of the simulator: errors near zero).
 *
 * Uses nothing but the public header, as an outside controller would.
 * Prints one JSON object: the reference's P1 and P2 (integral and peak,
 * sampled at the control rate), its joint rates and boundedness, and the
 * RMS and maximum tracking error per joint and at the tip.
 */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>

static const char usage[] =
    "Usage: jdt-control [OPTION]... POLICY\n"
    "Simulate an independent-joint PD controller tracking a reference motion.\n"
    "\n"
    "      --reference dp|pinv|local|local-p2  the policy's motion (default),\n"
    "                          the minimum-norm velocity J^+ xd, or the local\n"
    "                          minimum of |tau_d|^2 (|tau|^2) at each instant\n"
    "      --legs N            pinv/local: N motions back and forth (default 1)\n"
    "      --rate HZ           control rate (default 1000)\n"
    "      --substeps N        RK4 steps per control period (default 4)\n"
    "      --bandwidth WN      loop bandwidth, rad/s (default 30)\n"
    "      --damping Z         loop damping ratio (default 1)\n"
    "      --no-ff             no acceleration feedforward Dhat_ii ddtheta_ref\n"
    "      --tau-max A,B,C     actuator limits, N m (default none)\n"
    "      --noise SIGMA       position sensor noise, rad (default 0)\n"
    "      --mass-error F      plant masses = policy masses * (1 + F)\n"
    "      --theta0-error X    initial error of every joint, rad\n"
    "      --feedback          dp: joint 3 from the policy at the measured state\n"
    "      --feedback-accel    dp: the same, but joint 3 realises the policy's\n"
    "                          ddtheta3 through its own loop, Dhat_33 ddtheta3\n"
    "      --ideal             computed torque with the exact model (check)\n"
    "      --csv FILE          write t, errors, tip error and the measured\n"
    "                          joint rates at each period\n"
    "      --reference-csv FILE  write the reference at each period: t, theta,\n"
    "                          dtheta, ddtheta, tau_d, P1\n"
    "  -h, --help              this text\n"
    "\n"
    "Exit status: 0 success (also for a reference that fails: see \"bounded\"),\n"
    "1 library or file error, 2 usage error.\n";

typedef struct sim {
    jdt_robot plant;
    double tau[3];
} sim;

/* qdd = D(q)^-1 (tau - h(q, qd)) */
static int accel(const sim *s, const double q[3], const double qd[3],
                 double qdd[3])
{
    double D[9], h[3], z[3] = {0, 0, 0}, r[3], det;
    int i;
    if (jdt_inertia(&s->plant, q, D, NULL) ||
        jdt_dynamics(&s->plant, 1, q, qd, z, h, NULL, NULL))
        return -1;
    for (i = 0; i < 3; i++)
        r[i] = s->tau[i] - h[i];
    det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
          D[2] * (D[3] * D[7] - D[4] * D[6]);
    qdd[0] = (r[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (r[1] * D[8] - D[5] * r[2]) +
              D[2] * (r[1] * D[7] - D[4] * r[2])) / det;
    qdd[1] = (D[0] * (r[1] * D[8] - D[5] * r[2]) - r[0] * (D[3] * D[8] - D[5] * D[6]) +
              D[2] * (D[3] * r[2] - r[1] * D[6])) / det;
    qdd[2] = (D[0] * (D[4] * r[2] - r[1] * D[7]) - D[1] * (D[3] * r[2] - r[1] * D[6]) +
              r[0] * (D[3] * D[7] - D[4] * D[6])) / det;
    return 0;
}

static int rk4(const sim *s, double q[3], double qd[3], double h)
{
    double k1q[3], k1v[3], k2q[3], k2v[3], k3q[3], k3v[3], k4q[3], k4v[3];
    double tq[3], tv[3];
    int i;
    for (i = 0; i < 3; i++)
        k1q[i] = qd[i];
    if (accel(s, q, qd, k1v))
        return -1;
    for (i = 0; i < 3; i++) {
        tq[i] = q[i] + 0.5 * h * k1q[i];
        tv[i] = qd[i] + 0.5 * h * k1v[i];
        k2q[i] = tv[i];
    }
    if (accel(s, tq, tv, k2v))
        return -1;
    for (i = 0; i < 3; i++) {
        tq[i] = q[i] + 0.5 * h * k2q[i];
        tv[i] = qd[i] + 0.5 * h * k2v[i];
        k3q[i] = tv[i];
    }
    if (accel(s, tq, tv, k3v))
        return -1;
    for (i = 0; i < 3; i++) {
        tq[i] = q[i] + h * k3q[i];
        tv[i] = qd[i] + h * k3v[i];
        k4q[i] = tv[i];
    }
    if (accel(s, tq, tv, k4v))
        return -1;
    for (i = 0; i < 3; i++) {
        q[i] += h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
    return 0;
}

static unsigned long long rng = 0x2545F4914F6CDD1Dull;
static double gauss(void)
{
    double u, v;
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    u = ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    v = (double)(rng >> 11) / 9007199254740992.0;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* ------------------------------------------------------------------ */
/* References                                                          */
/* ------------------------------------------------------------------ */

enum { REF_DP, REF_PINV, REF_LOCAL, REF_LOCAL_P2, REF_COUNT };

/* One sample of a reference motion. */
typedef struct refpt {
    double th[3], dth[3], ddth[3], tau[3], taud[3];
} refpt;

/* The motion: `legs` copies of the path, odd ones run backwards. */
typedef struct task {
    jdt_problem leg[2];
    double T;
    long legs;
} task;

static const jdt_problem *leg_at(const task *k, double t, double *tl)
{
    long j = (long)floor(t / k->T);
    if (j > k->legs - 1)
        j = k->legs - 1;
    if (j < 0)
        j = 0;
    *tl = t - (double)j * k->T;
    return &k->leg[j & 1];
}

static void fill(refpt *o, const jdt_resolved *r, double alpha)
{
    int i;
    for (i = 0; i < 3; i++) {
        o->th[i] = r->theta[i];
        o->dth[i] = r->dtheta[i];
        o->ddth[i] = r->ddtheta0[i] + r->ddtheta1[i] * alpha;
        o->tau[i] = r->tau0[i] + r->tau1[i] * alpha;
        o->taud[i] = r->tau_d0[i] + r->tau_d1[i] * alpha;
    }
}

/* dp: the policy's motion at time t, joint 3 quadratic within stage k. */
static int ref_dp(const jdt_problem *p, const jdt_trace_row *rows, int32_t N,
                  double t, refpt *o, jdt_error *e)
{
    const double dt = p->path.duration / (double)(N - 1);
    /* at a stage time t_k (up to rounding) stage k's acceleration applies */
    int32_t k = (int32_t)floor(t / dt + 1e-9);
    double tau_s, a, th3, w3;
    jdt_resolved r;
    int rc;
    if (k > N - 2)
        k = N - 2;
    if (k < 0)
        k = 0;
    tau_s = t - rows[k].t;
    a = rows[k].ddtheta[2];
    th3 = rows[k].theta[2] + rows[k].dtheta[2] * tau_s + 0.5 * a * tau_s * tau_s;
    w3 = rows[k].dtheta[2] + a * tau_s;
    if ((rc = jdt_resolve(p, t, th3, w3, &r, e)))
        return rc;
    fill(o, &r, a);
    return JDT_OK;
}

/* The inverse of the 2x2 A = J J^T applied to b. */
static void solve_jjt(const double J[6], const double b[2], double y[2])
{
    const double a00 = J[0] * J[0] + J[1] * J[1] + J[2] * J[2];
    const double a01 = J[0] * J[3] + J[1] * J[4] + J[2] * J[5];
    const double a11 = J[3] * J[3] + J[4] * J[4] + J[5] * J[5];
    const double det = a00 * a11 - a01 * a01;
    y[0] = (a11 * b[0] - a01 * b[1]) / det;
    y[1] = (a00 * b[1] - a01 * b[0]) / det;
}

/* pinv: dtheta3 = (J^+ xd)_3 at (t, theta3); with `o`, the whole sample. */
static int pinv_eval(const task *k, double t, double th3, double *w3,
                     refpt *o, jdt_error *e)
{
    double tl, J[6], xd[2], xdd[2], y[2], qd[3];
    const jdt_problem *p = leg_at(k, t, &tl);
    jdt_resolved r;
    int i, j, rc;
    if ((rc = jdt_resolve(p, tl, th3, 0.0, &r, e)))
        return rc;
    jdt_jacobian(&p->robot, r.theta, NULL, J, NULL, NULL);
    jdt_path_eval(&p->path, tl, NULL, xd, xdd, NULL);
    solve_jjt(J, xd, y);
    for (i = 0; i < 3; i++)
        qd[i] = J[i] * y[0] + J[3 + i] * y[1];
    *w3 = qd[2];
    if (!o)
        return JDT_OK;
    {
        /* qdd = Jdot^T y + J^T (J J^T)^-1 (xdd - Jdot qd - J Jdot^T y) */
        double c[2], u[2], z[2], w[3], qdd3;
        jdt_jacobian(&p->robot, r.theta, qd, NULL, c, NULL);
        for (j = 0; j < 3; j++) {
            double vp[3], vm[3], bp[2], bm[2];
            for (i = 0; i < 3; i++)
                vp[i] = vm[i] = qd[i];
            vp[j] += 1.0;
            vm[j] -= 1.0;
            jdt_jacobian(&p->robot, r.theta, vp, NULL, bp, NULL);
            jdt_jacobian(&p->robot, r.theta, vm, NULL, bm, NULL);
            /* Jdot e_j = (bp - bm) / 4; (Jdot^T y)_j = y . Jdot e_j */
            w[j] = 0.25 * (y[0] * (bp[0] - bm[0]) + y[1] * (bp[1] - bm[1]));
        }
        for (i = 0; i < 2; i++)
            u[i] = xdd[i] - c[i] -
                   (J[3 * i] * w[0] + J[3 * i + 1] * w[1] + J[3 * i + 2] * w[2]);
        solve_jjt(J, u, z);
        qdd3 = w[2] + J[2] * z[0] + J[5] * z[1];
        if ((rc = jdt_resolve(p, tl, th3, qd[2], &r, e)))
            return rc;
        fill(o, &r, qdd3);
    }
    return JDT_OK;
}

/* local: alpha* minimising |tau_d0 + tau_d1 alpha|^2 at (t, theta3, w3);
 * local-p2 (p2 = 1): |tau0 + tau1 alpha|^2. */
static int local_eval(const task *k, int p2, double t, double th3, double w3,
                      double *alpha, refpt *o, jdt_error *e)
{
    double tl, num = 0.0, den = 0.0;
    const jdt_problem *p = leg_at(k, t, &tl);
    jdt_resolved r;
    int i, rc;
    if ((rc = jdt_resolve(p, tl, th3, w3, &r, e)))
        return rc;
    for (i = 0; i < 3; i++) {
        const double c0 = p2 ? r.tau0[i] : r.tau_d0[i], c1 = p2 ? r.tau1[i] : r.tau_d1[i];
        num += c0 * c1;
        den += c1 * c1;
    }
    if (!(den > 0.0) || !isfinite(num / den)) {
        if (e) {
            e->code = JDT_E_INFEASIBLE;
            snprintf(e->message, sizeof e->message,
                     "t = %.9g s: the criterion does not depend on ddtheta3", t);
        }
        return JDT_E_INFEASIBLE;
    }
    *alpha = -num / den;
    if (o)
        fill(o, &r, *alpha);
    return JDT_OK;
}

/* One RK4 step of the pinv (theta3) or local (theta3, dtheta3) reference. */
static int ref_step(int kind, const task *k, double t, double hs, double *th3,
                    double *w3, jdt_error *e)
{
    double k1[2], k2[2], k3[2], k4[2];
    const int p2 = kind == REF_LOCAL_P2;
    int rc;
    if (kind == REF_PINV) {
        if ((rc = pinv_eval(k, t, *th3, &k1[0], NULL, e)) ||
            (rc = pinv_eval(k, t + 0.5 * hs, *th3 + 0.5 * hs * k1[0], &k2[0], NULL, e)) ||
            (rc = pinv_eval(k, t + 0.5 * hs, *th3 + 0.5 * hs * k2[0], &k3[0], NULL, e)) ||
            (rc = pinv_eval(k, t + hs, *th3 + hs * k3[0], &k4[0], NULL, e)))
            return rc;
        *th3 += hs / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
        return JDT_OK;
    }
    k1[0] = *w3;
    if ((rc = local_eval(k, p2, t, *th3, k1[0], &k1[1], NULL, e)))
        return rc;
    k2[0] = *w3 + 0.5 * hs * k1[1];
    if ((rc = local_eval(k, p2, t + 0.5 * hs, *th3 + 0.5 * hs * k1[0], k2[0],
                         &k2[1], NULL, e)))
        return rc;
    k3[0] = *w3 + 0.5 * hs * k2[1];
    if ((rc = local_eval(k, p2, t + 0.5 * hs, *th3 + 0.5 * hs * k2[0], k3[0],
                         &k3[1], NULL, e)))
        return rc;
    k4[0] = *w3 + hs * k3[1];
    if ((rc = local_eval(k, p2, t + hs, *th3 + hs * k3[0], k4[0], &k4[1], NULL, e)))
        return rc;
    *th3 += hs / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
    *w3 += hs / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
    return JDT_OK;
}

static const char *const ref_names[] = {"dp", "pinv", "local", "local-p2"};

/* ------------------------------------------------------------------ */

static void json_vec(const char *key, const double *v, int n, int ok)
{
    int i;
    printf(", \"%s\": ", key);
    if (!ok) {
        fputs("null", stdout);
        return;
    }
    putchar('[');
    for (i = 0; i < n; i++) {
        if (i)
            fputs(", ", stdout);
        cli_json_number(stdout, v[i]);
    }
    putchar(']');
}

static void json_num(const char *key, double v, int ok)
{
    printf(", \"%s\": ", key);
    if (ok)
        cli_json_number(stdout, v);
    else
        fputs("null", stdout);
}

int main(int argc, char **argv)
{
    const char *file = NULL, *csv = NULL, *rcsv = NULL, *legs_s = "1", *rate_s = "1000";
    double rate = 1000.0, wn = 30.0, zeta = 1.0, noise = 0.0, merr = 0.0,
           th0err = 0.0, tmax[3] = {INFINITY, INFINITY, INFINITY};
    long substeps = 4, legs = 1;
    /* feedback mode: off, the policy's tau3, or its ddtheta3 */
    enum { FB_OFF, FB_TORQUE, FB_ACCEL };
    static const char *const fb_flags[] = {"", "--feedback", "--feedback-accel"};
    static const char *const fb_modes[] = {"track", "feedback", "feedback-accel"};
    int ff = 1, feedback = FB_OFF, ideal = 0, kind = REF_DP, i, rc;
    jdt_policy *pol;
    jdt_problem p;
    jdt_trace_row *rows = NULL;
    jdt_error e, fail_e;
    task k;
    sim s;
    refpt *ref;
    double Dhat[3], q[3], qd[3], sum2[3] = {0, 0, 0}, emax[3] = {0, 0, 0};
    double tip2 = 0.0, tipmax = 0.0, kp, kd, h, T, fail_t = 0.0, leave_t = -1.0;
    double int_p1 = 0.0, int_p2 = 0.0, peak_p1 = 0.0, peak_p2 = 0.0;
    double maxw[3] = {0, 0, 0}, taumax[3] = {0, 0, 0}, qdmax[3] = {0, 0, 0}, wlim;
    long steps, n, nref, nsat = 0, nfall = 0;
    int32_t N;
    FILE *out = NULL;

    cli_prog = "jdt-control";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return 0;
        } else if (!strcmp(a, "--reference")) {
            const char *v = cli_value(argc, argv, &i);
            for (kind = 0; kind < REF_COUNT; kind++)
                if (!strcmp(v, ref_names[kind]))
                    break;
            if (kind == REF_COUNT)
                cli_usage_error("--reference = \"%s\": must be dp, pinv, local or "
                                "local-p2%s", v, "");
        } else if (!strcmp(a, "--legs")) {
            legs_s = cli_value(argc, argv, &i);
            legs = cli_long(a, legs_s);
        } else if (!strcmp(a, "--rate")) {
            rate_s = cli_value(argc, argv, &i);
            rate = cli_double(a, rate_s);
        } else if (!strcmp(a, "--substeps")) {
            substeps = cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--bandwidth")) {
            wn = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--damping")) {
            zeta = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--no-ff")) {
            ff = 0;
        } else if (!strcmp(a, "--tau-max")) {
            cli_vec(a, cli_value(argc, argv, &i), tmax, 3);
        } else if (!strcmp(a, "--noise")) {
            noise = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--mass-error")) {
            merr = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--theta0-error")) {
            th0err = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--feedback")) {
            feedback = FB_TORQUE;
        } else if (!strcmp(a, "--feedback-accel")) {
            feedback = FB_ACCEL;
        } else if (!strcmp(a, "--ideal")) {
            ideal = 1;
        } else if (!strcmp(a, "--csv")) {
            csv = cli_value(argc, argv, &i);
        } else if (!strcmp(a, "--reference-csv")) {
            rcsv = cli_value(argc, argv, &i);
        } else if (a[0] == '-' && a[1] != '\0') {
            cli_usage_error("unknown option \"%s\"%s", a, "");
        } else if (file) {
            cli_usage_error("more than one POLICY (\"%s\")%s", a, "");
        } else {
            file = a;
        }
    }
    if (!file)
        cli_usage_error("missing POLICY%s%s", "", "");
    if (!(rate > 0.0) || substeps < 1 || substeps > 1000)
        cli_usage_error("--rate must be > 0 and --substeps in 1..1000%s%s", "", "");
    if (!(wn > 0.0) || !(zeta > 0.0) || !(noise >= 0.0) || !(merr > -1.0))
        cli_usage_error("--bandwidth and --damping must be > 0, --noise >= 0, "
                        "--mass-error > -1%s%s", "", "");
    for (i = 0; i < 3; i++)
        if (!(tmax[i] > 0.0))
            cli_usage_error("--tau-max: every limit must be > 0%s%s", "", "");
    if (legs < 1 || legs > 1000)
        cli_usage_error("--legs = \"%s\": must be in 1..1000%s", legs_s, "");
    if (legs > 1 && kind == REF_DP)
        cli_usage_error("--legs = \"%s\" needs --reference pinv or local "
                        "(a policy plans one motion)%s", legs_s, "");
    if (feedback && kind != REF_DP)
        cli_usage_error("%s needs --reference dp, not \"%s\"",
                        fb_flags[feedback], ref_names[kind]);
    if (feedback && ideal)
        cli_usage_error("%s and --ideal exclude each other%s",
                        fb_flags[feedback], "");
    if ((rc = jdt_policy_open(file, &pol, &e)))
        return cli_fail(rc, &e);
    jdt_policy_problem(pol, &p, NULL);
    N = (int32_t)jdt_policy_stages(pol);
    T = p.path.duration;
    k.T = T;
    k.legs = legs;
    k.leg[0] = k.leg[1] = p;
    for (i = 0; i < 2; i++) {
        k.leg[1].path.start[i] = p.path.end[i];
        k.leg[1].path.end[i] = p.path.start[i];
    }
    if (kind != REF_DP)
        k.leg[0].a1_min = k.leg[1].a1_min = 1e-300; /* tau3 is no control here */
    if (kind == REF_DP) {
        rows = malloc((size_t)N * sizeof *rows);
        if (!rows)
            return 1;
        if ((rc = jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, (size_t)N,
                            NULL, &e)))
            return cli_fail(rc, &e);
    }
    s.plant = p.robot;
    for (i = 0; i < 3; i++)
        s.plant.mass[i] *= 1.0 + merr;
    if ((rc = jdt_constant_inertia(&p.robot, Dhat, &e)))
        return cli_fail(rc, &e);
    kp = wn * wn;
    kd = 2.0 * zeta * wn;
    if (!((double)legs * T * rate <= 5e7))
        cli_usage_error("--rate = \"%s\", --legs = \"%s\": more than 5e7 control "
                        "periods", rate_s, legs_s);
    steps = (long)floor((double)legs * T * rate + 0.5);
    if (steps < 1)
        steps = 1;
    h = (double)legs * T / (double)steps;
    ref = malloc((size_t)(steps + 1) * sizeof *ref);
    if (!ref) {
        fprintf(stderr, "jdt-control: error: out of memory for %ld samples\n", steps + 1);
        return 1;
    }

    /* the reference at every control instant */
    fail_e.code = 0;
    fail_e.message[0] = '\0';
    if (kind == REF_DP) {
        for (n = 0; n <= steps; n++)
            if ((rc = ref_dp(&p, rows, N, (double)n * h, &ref[n], &e)))
                return cli_fail(rc, &e);
        nref = steps + 1;
    } else {
        const double hs = h / (double)substeps;
        double th3 = p.start_theta3, w3 = p.start_dtheta3, alpha;
        for (n = 0; n <= steps; n++) {
            const double t = (double)n * h;
            long m;
            rc = kind == REF_PINV ? pinv_eval(&k, t, th3, &w3, &ref[n], &fail_e)
                                  : local_eval(&k, kind == REF_LOCAL_P2, t, th3, w3,
                                               &alpha, &ref[n], &fail_e);
            if (rc) {
                fail_t = t;
                break;
            }
            if (n == steps)
                break;
            for (m = 0; m < substeps && !rc; m++)
                if ((rc = ref_step(kind, &k, t + (double)m * hs, hs, &th3, &w3, &fail_e)))
                    fail_t = t + (double)m * hs;
            if (rc) {
                n++;
                break;
            }
        }
        nref = rc ? n : steps + 1;
    }
    for (n = 0; n < nref; n++) {
        double p1 = 0.0, p2 = 0.0;
        const double *th = ref[n].th, *w = ref[n].dth;
        for (i = 0; i < 3; i++) {
            p1 += ref[n].taud[i] * ref[n].taud[i];
            p2 += ref[n].tau[i] * ref[n].tau[i];
            maxw[i] = fabs(w[i]) > maxw[i] ? fabs(w[i]) : maxw[i];
        }
        if (n < steps) {
            int_p1 += h * p1;
            int_p2 += h * p2;
        }
        peak_p1 = p1 > peak_p1 ? p1 : peak_p1;
        peak_p2 = p2 > peak_p2 ? p2 : peak_p2;
        if (leave_t < 0.0 &&
            !(th[2] >= p.grid.theta3.min && th[2] <= p.grid.theta3.max &&
              w[2] >= p.grid.dtheta3.min && w[2] <= p.grid.dtheta3.max))
            leave_t = (double)n * h;
    }
    if (rcsv) {
        FILE *f = fopen(rcsv, "w");
        if (!f) {
            fprintf(stderr, "jdt-control: error: cannot write \"%s\"\n", rcsv);
            return 1;
        }
        fputs("t,theta1,theta2,theta3,dtheta1,dtheta2,dtheta3,ddtheta1,ddtheta2,"
              "ddtheta3,tau_d1,tau_d2,tau_d3,P1\n", f);
        for (n = 0; n < nref; n++) {
            const refpt *r = &ref[n];
            fprintf(f, "%.17g", (double)n * h);
            for (i = 0; i < 3; i++)
                fprintf(f, ",%.17g", r->th[i]);
            for (i = 0; i < 3; i++)
                fprintf(f, ",%.17g", r->dth[i]);
            for (i = 0; i < 3; i++)
                fprintf(f, ",%.17g", r->ddth[i]);
            for (i = 0; i < 3; i++)
                fprintf(f, ",%.17g", r->taud[i]);
            fprintf(f, ",%.17g\n",
                    r->taud[0] * r->taud[0] + r->taud[1] * r->taud[1] +
                        r->taud[2] * r->taud[2]);
        }
        if (fclose(f)) {
            fprintf(stderr, "jdt-control: error: cannot write \"%s\"\n", rcsv);
            return 1;
        }
    }

    /* the closed loop, if the reference exists over the whole motion */
    if (nref == steps + 1) {
        for (i = 0; i < 3; i++) {
            q[i] = ref[0].th[i] + th0err;
            qd[i] = ref[0].dth[i];
        }
        if (csv && !(out = fopen(csv, "w"))) {
            fprintf(stderr, "jdt-control: error: cannot write \"%s\"\n", csv);
            return 1;
        }
        if (out)
            fputs("t,e1,e2,e3,tip_error,dtheta1,dtheta2,dtheta3\n", out);
        for (n = 0; n <= steps; n++) {
            const double t = (double)n * h;
            double th[3], dth[3], ddth[3], qm[3], tip[2], x[2], err[3], tl;
            const jdt_problem *pl = leg_at(&k, t, &tl);
            int sat = 0;
            for (i = 0; i < 3; i++) {
                th[i] = ref[n].th[i];
                dth[i] = ref[n].dth[i];
                ddth[i] = ref[n].ddth[i];
                qm[i] = q[i] + noise * gauss();
                err[i] = th[i] - q[i];
            }
            jdt_fk(&p.robot, q, tip, NULL);
            jdt_path_eval(&pl->path, tl, x, NULL, NULL, NULL);
            {
                const double te = hypot(tip[0] - x[0], tip[1] - x[1]);
                tip2 += te * te;
                tipmax = te > tipmax ? te : tipmax;
                for (i = 0; i < 3; i++) {
                    sum2[i] += err[i] * err[i];
                    emax[i] = fabs(err[i]) > emax[i] ? fabs(err[i]) : emax[i];
                    qdmax[i] = fabs(qd[i]) > qdmax[i] ? fabs(qd[i]) : qdmax[i];
                }
                if (out)
                    fprintf(out, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, err[0],
                            err[1], err[2], te, qd[0], qd[1], qd[2]);
            }
            if (n == steps)
                break;
            if (ideal) {
                /* computed torque: the exact model of the plant */
                double D[9], hb[3], z[3] = {0, 0, 0}, v[3];
                jdt_inertia(&s.plant, q, D, NULL);
                jdt_dynamics(&s.plant, 1, q, qd, z, hb, NULL, NULL);
                for (i = 0; i < 3; i++)
                    v[i] = ddth[i] + kp * (th[i] - qm[i]) + kd * (dth[i] - qd[i]);
                for (i = 0; i < 3; i++)
                    s.tau[i] = D[3 * i] * v[0] + D[3 * i + 1] * v[1] +
                               D[3 * i + 2] * v[2] + hb[i];
            } else {
                if (feedback) {
                    jdt_command c;
                    if (jdt_policy_query(pol, t, qm[2], qd[2], &c, &e) == JDT_OK) {
                        for (i = 0; i < 2; i++) {
                            th[i] = c.theta[i];
                            dth[i] = c.dtheta[i];
                            ddth[i] = c.ddtheta[i];
                        }
                        /* the policy's torque, or its acceleration
                         * through the decoupled joint-3 model */
                        s.tau[2] = feedback == FB_ACCEL ? Dhat[2] * c.ddtheta[2] : c.tau3;
                    } else {
                        /* off the grid or infeasible: PD on the nominal motion */
                        nfall++;
                        s.tau[2] = Dhat[2] * (kp * (th[2] - qm[2]) + kd * (dth[2] - qd[2]));
                    }
                }
                for (i = 0; i < 3; i++) {
                    if (feedback && i == 2)
                        continue;
                    s.tau[i] = Dhat[i] * ((ff ? ddth[i] : 0.0) + kp * (th[i] - qm[i]) +
                                          kd * (dth[i] - qd[i]));
                }
            }
            for (i = 0; i < 3; i++) {
                if (s.tau[i] > tmax[i] || s.tau[i] < -tmax[i]) {
                    s.tau[i] = s.tau[i] > 0.0 ? tmax[i] : -tmax[i];
                    sat = 1;
                }
                taumax[i] = fabs(s.tau[i]) > taumax[i] ? fabs(s.tau[i]) : taumax[i];
            }
            nsat += sat;
            {
                long m;
                for (m = 0; m < substeps; m++)
                    if (rk4(&s, q, qd, h / (double)substeps)) {
                        fprintf(stderr, "jdt-control: error: the plant's dynamics "
                                        "failed at t = %.9g s\n", t);
                        return 1;
                    }
            }
        }
        if (out && fclose(out)) {
            fprintf(stderr, "jdt-control: error: cannot write \"%s\"\n", csv);
            return 1;
        }
    }
    {
        const int ok = nref == steps + 1;
        const double m = (double)(steps + 1);
        double rms[3];
        int bounded = ok;
        wlim = fmax(fabs(p.grid.dtheta3.min), fabs(p.grid.dtheta3.max));
        for (i = 0; i < 3; i++) {
            rms[i] = sqrt(sum2[i] / m);
            bounded = bounded && maxw[i] <= wlim;
        }
        printf("{\"policy\": ");
        cli_json_string(stdout, file);
        printf(", \"criterion\": \"%s\", \"profile\": \"%s\", \"reference\": \"%s\", "
               "\"legs\": %ld, \"duration\": %.9g, \"mode\": \"%s\", "
               "\"rate_hz\": %.6g, \"bandwidth\": %.6g, \"damping\": %.6g, "
               "\"ff\": %s, \"mass_error\": %.6g, \"noise\": %.6g, "
               "\"theta0_error\": %.6g",
               p.criterion == JDT_CRITERION_P1 ? "P1" : "P2",
               p.path.profile == JDT_PROFILE_CUBIC ? "cubic" : "quintic",
               ref_names[kind], legs, (double)legs * T,
               ideal ? "ideal" : fb_modes[feedback], rate, wn, zeta,
               ff ? "true" : "false", merr, noise, th0err);
        printf(", \"feasible\": %s, \"bounded\": %s, \"rate_limit\": %.9g, "
               "\"in_grid\": %s",
               ok ? "true" : "false", bounded ? "true" : "false", wlim,
               leave_t < 0.0 ? "true" : "false");
        json_num("failed_at", fail_t, !ok);
        printf(", \"failure\": ");
        if (ok)
            fputs("null", stdout);
        else
            cli_json_string(stdout, fail_e.message);
        json_num("left_grid_at", leave_t, leave_t >= 0.0);
        json_num("int_P1", int_p1, 1);
        json_num("peak_P1", peak_p1, 1);
        json_num("int_P2", int_p2, 1);
        json_num("peak_P2", peak_p2, 1);
        json_vec("max_abs_dtheta", maxw, 3, 1);
        json_num("final_abs_dtheta3", fabs(ref[nref - 1].dth[2]), ok);
        json_num("theta3_drift", ref[nref - 1].th[2] - ref[0].th[2], ok);
        json_vec("rms_error", rms, 3, ok);
        json_vec("max_error", emax, 3, ok);
        json_num("rms_tip_error", sqrt(tip2 / m), ok);
        json_num("max_tip_error", tipmax, ok);
        json_vec("max_abs_tau", taumax, 3, ok);
        json_num("saturated_fraction", (double)nsat / (double)steps, ok);
        json_vec("max_abs_qd", qdmax, 3, ok);
        json_num("query_fallbacks", (double)nfall, ok && feedback);
        printf("}\n");
    }
    free(ref);
    free(rows);
    jdt_policy_close(pol);
    return 0;
}
