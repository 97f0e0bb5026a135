/* jdt-control - closed-loop simulation of an independent-joint controller
 * tracking a policy's motion on the full 3R dynamics.
 *
 * The reference is the policy's traced motion: between stages joint 3
 * moves with its constant ddtheta3, and joints 1 and 2 follow from the
 * redundancy resolution at each instant (jdt_resolve).  Each joint has its
 * own PD loop with the constant inertia Dhat_ii (eqs 6-8):
 *     tau_i = Dhat_ii (ff * ddtheta_ref_i + kp e_i + kd de_i),
 *     kp = wn^2, kd = 2 zeta wn,
 * clipped to the actuator limits; the joint disturbance torque is what the
 * loops do not see.  With --feedback, joint 3 takes the policy's tau3 at
 * the measured (theta3, dtheta3) (jdt_policy_query) and joints 1 and 2
 * track the references the query gives for that measured state.  The
 * plant is D(q) qdd + h(q, qd) = tau (jdt_inertia, jdt_dynamics), with
 * masses scaled by --mass-error, integrated by RK4 with the torque held
 * over each control period.  --ideal replaces the loops by computed torque
 * with the exact model (a check of the simulator: errors near zero).
 *
 * Uses nothing but the public header, as an outside controller would.
 * Prints one JSON object: RMS and maximum error per joint and at the tip.
 */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>

static const char usage[] =
    "Usage: jdt-control [OPTION]... POLICY\n"
    "Simulate an independent-joint PD controller tracking the policy's motion.\n"
    "\n"
    "      --rate HZ           control rate (default 1000)\n"
    "      --substeps N        RK4 steps per control period (default 4)\n"
    "      --bandwidth WN      loop bandwidth, rad/s (default 30)\n"
    "      --damping Z         loop damping ratio (default 1)\n"
    "      --no-ff             no acceleration feedforward Dhat_ii ddtheta_ref\n"
    "      --tau-max A,B,C     actuator limits, N m (default none)\n"
    "      --noise SIGMA       position sensor noise, rad (default 0)\n"
    "      --mass-error F      plant masses = policy masses * (1 + F)\n"
    "      --theta0-error X    initial error of every joint, rad\n"
    "      --feedback          joint 3 from the policy at the measured state\n"
    "      --ideal             computed torque with the exact model (check)\n"
    "      --csv FILE          write t, errors and tip error at each period\n"
    "  -h, --help              this text\n";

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

/* The nominal motion at time t: joint 3 quadratic within stage k. */
static int reference(const jdt_problem *p, const jdt_trace_row *rows,
                     int32_t N, double t, double th[3], double dth[3],
                     double ddth[3], jdt_error *e)
{
    const double dt = p->path.duration / (double)(N - 1);
    int32_t k = (int32_t)(t / dt);
    double tau_s, a, th3, w3;
    jdt_resolved r;
    int i, rc;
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
    for (i = 0; i < 3; i++) {
        th[i] = r.theta[i];
        dth[i] = r.dtheta[i];
        ddth[i] = r.ddtheta0[i] + r.ddtheta1[i] * a;
    }
    return JDT_OK;
}

int main(int argc, char **argv)
{
    const char *file = NULL, *csv = NULL;
    double rate = 1000.0, wn = 30.0, zeta = 1.0, noise = 0.0, merr = 0.0,
           th0err = 0.0, tmax[3] = {INFINITY, INFINITY, INFINITY};
    long substeps = 4;
    int ff = 1, feedback = 0, ideal = 0, i, rc;
    jdt_policy *pol;
    jdt_problem p;
    jdt_trace_row *rows;
    jdt_error e;
    sim s;
    double Dhat[3], q[3], qd[3], sum2[3] = {0, 0, 0}, emax[3] = {0, 0, 0};
    double tip2 = 0.0, tipmax = 0.0, kp, kd, h, T;
    long steps, n;
    int32_t N;
    FILE *out = NULL;

    cli_prog = "jdt-control";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return 0;
        } else if (!strcmp(a, "--rate")) {
            rate = cli_double(a, cli_value(argc, argv, &i));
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
            feedback = 1;
        } else if (!strcmp(a, "--ideal")) {
            ideal = 1;
        } else if (!strcmp(a, "--csv")) {
            csv = cli_value(argc, argv, &i);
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
    if ((rc = jdt_policy_open(file, &pol, &e)))
        return cli_fail(rc, &e);
    jdt_policy_problem(pol, &p, NULL);
    N = (int32_t)jdt_policy_stages(pol);
    rows = malloc((size_t)N * sizeof *rows);
    if (!rows)
        return 1;
    if ((rc = jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, (size_t)N,
                        NULL, &e)))
        return cli_fail(rc, &e);
    s.plant = p.robot;
    for (i = 0; i < 3; i++)
        s.plant.mass[i] *= 1.0 + merr;
    if ((rc = jdt_constant_inertia(&p.robot, Dhat, &e)))
        return cli_fail(rc, &e);
    kp = wn * wn;
    kd = 2.0 * zeta * wn;
    T = p.path.duration;
    steps = (long)floor(T * rate + 0.5);
    h = T / (double)steps;
    for (i = 0; i < 3; i++) {
        q[i] = rows[0].theta[i] + th0err;
        qd[i] = rows[0].dtheta[i];
    }
    if (csv && !(out = fopen(csv, "w"))) {
        fprintf(stderr, "jdt-control: error: cannot write \"%s\"\n", csv);
        return 1;
    }
    if (out)
        fputs("t,e1,e2,e3,tip_error\n", out);
    for (n = 0; n <= steps; n++) {
        const double t = (double)n * h;
        double th[3], dth[3], ddth[3], qm[3], x[2], tip[2], err[3];
        if ((rc = reference(&p, rows, N, t, th, dth, ddth, &e)))
            return cli_fail(rc, &e);
        for (i = 0; i < 3; i++) {
            qm[i] = q[i] + noise * gauss();
            err[i] = th[i] - q[i];
        }
        jdt_fk(&p.robot, q, tip, NULL);
        jdt_path_eval(&p.path, t, x, NULL, NULL, NULL);
        {
            const double te = hypot(tip[0] - x[0], tip[1] - x[1]);
            tip2 += te * te;
            tipmax = te > tipmax ? te : tipmax;
            for (i = 0; i < 3; i++) {
                sum2[i] += err[i] * err[i];
                emax[i] = fabs(err[i]) > emax[i] ? fabs(err[i]) : emax[i];
            }
            if (out)
                fprintf(out, "%.9g,%.9g,%.9g,%.9g,%.9g\n", t, err[0], err[1],
                        err[2], te);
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
                    s.tau[2] = c.tau3;
                } else {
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
        for (i = 0; i < 3; i++)
            s.tau[i] = s.tau[i] > tmax[i] ? tmax[i] : s.tau[i] < -tmax[i] ? -tmax[i] : s.tau[i];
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
    n = steps + 1;
    printf("{\"policy\": ");
    cli_json_string(stdout, file);
    printf(", \"criterion\": \"%s\", \"mode\": \"%s\", \"rate_hz\": %.6g, "
           "\"bandwidth\": %.6g, \"damping\": %.6g, \"ff\": %s, "
           "\"mass_error\": %.6g, \"noise\": %.6g, \"theta0_error\": %.6g, "
           "\"rms_error\": [%.6g, %.6g, %.6g], \"max_error\": [%.6g, %.6g, %.6g], "
           "\"rms_tip_error\": %.6g, \"max_tip_error\": %.6g}\n",
           p.criterion == JDT_CRITERION_P1 ? "P1" : "P2",
           ideal ? "ideal" : feedback ? "feedback" : "track", rate, wn, zeta,
           ff ? "true" : "false", merr, noise, th0err, sqrt(sum2[0] / (double)n),
           sqrt(sum2[1] / (double)n), sqrt(sum2[2] / (double)n), emax[0], emax[1],
           emax[2], sqrt(tip2 / (double)n), tipmax);
    free(rows);
    jdt_policy_close(pol);
    return 0;
}
