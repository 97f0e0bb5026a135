/*
 * test-trace.c - properties of traced motions and of the policy file round
 * trip.  Every traced trajectory: follows the path at every stage (tip
 * error < 1e-9 m), keeps tau3 within its bounds, starts at the initial
 * state, ends with |dtheta3| within half a cell, integrates with the
 * solver's step, and its torques are the model's inverse dynamics of its
 * joint motion.  A policy written, closed and reopened traces bit for bit
 * the same.
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

static char tmpdir[256];

static void small_problem(jdt_problem *p, int interp, int criterion,
                          int profile)
{
    ck_assert_int_eq(jdt_problem_preset(p, "paper", NULL), JDT_OK);
    p->interp = interp;
    p->criterion = criterion;
    p->path.profile = profile;
    p->grid.theta3.n = 241;
    p->grid.dtheta3.n = 41;
    p->grid.tau3.n = 41;
    p->grid.stages = 61;
}

static void check_trace(const jdt_policy *pol, double th0, double w0)
{
    jdt_problem p;
    jdt_trace_row *rows;
    jdt_trace_summary s;
    jdt_error e;
    size_t n = jdt_policy_stages(pol), k;
    double hw, dt, sum = 0;
    int rc;
    jdt_policy_problem(pol, &p, NULL);
    hw = (p.grid.dtheta3.max - p.grid.dtheta3.min) / (p.grid.dtheta3.n - 1);
    dt = p.path.duration / (p.grid.stages - 1);
    rows = malloc(n * sizeof *rows);
    rc = jdt_trace(pol, th0, w0, rows, n, &s, &e);
    ck_assert_msg(rc == JDT_OK, "trace from (%g, %g): %s", th0, w0, e.message);
    ck_assert(rows[0].theta[2] == th0 && rows[0].dtheta[2] == w0);
    ck_assert(rows[0].t == 0.0 && rows[n - 1].t == p.path.duration);
    ck_assert_msg(fabs(rows[n - 1].dtheta[2]) <= 0.5 * hw,
                  "final dtheta3 = %g, half cell %g", rows[n - 1].dtheta[2],
                  0.5 * hw);
    for (k = 0; k < n; k++) {
        const jdt_trace_row *r = rows + k;
        double x[2], tip[2], tau[3], taud[3];
        int q;
        jdt_path_eval(&p.path, r->t, x, NULL, NULL, NULL);
        jdt_fk(&p.robot, r->theta, tip, NULL);
        ck_assert_msg(hypot(tip[0] - x[0], tip[1] - x[1]) < 1e-9,
                      "stage %zu: tip error %g", k,
                      hypot(tip[0] - x[0], tip[1] - x[1]));
        ck_assert(hypot(r->tip[0] - x[0], r->tip[1] - x[1]) < 1e-9);
        ck_assert_msg(r->tau[2] >= p.grid.tau3.min - 1e-9 &&
                          r->tau[2] <= p.grid.tau3.max + 1e-9,
                      "stage %zu: tau3 = %g", k, r->tau[2]);
        ck_assert(r->theta[2] >= p.grid.theta3.min &&
                  r->theta[2] <= p.grid.theta3.max);
        /* the reported torques are the inverse dynamics of the motion */
        jdt_dynamics(&p.robot, 1, r->theta, r->dtheta, r->ddtheta, tau, taud,
                     NULL);
        for (q = 0; q < 3; q++) {
            ck_assert(fabs(tau[q] - r->tau[q]) <= 1e-9 * fmax(1, fabs(tau[q])));
            ck_assert(fabs(taud[q] - r->tau_d[q]) <=
                      1e-9 * fmax(1, fabs(taud[q])));
        }
        ck_assert(fabs(r->P1 - (taud[0] * taud[0] + taud[1] * taud[1] +
                                taud[2] * taud[2])) <= 1e-9 * fmax(1, r->P1));
        if (k + 1 < n) {
            const jdt_trace_row *r2 = r + 1;
            /* the solver's integrator: ddtheta3 held over the stage */
            ck_assert(fabs(r2->dtheta[2] - (r->dtheta[2] + r->ddtheta[2] * dt)) <
                      1e-12);
            ck_assert(fabs(r2->theta[2] -
                           (r->theta[2] + r->dtheta[2] * dt +
                            0.5 * r->ddtheta[2] * dt * dt)) < 1e-12);
            sum += dt * (p.criterion == JDT_CRITERION_P1 ? r->P1 : r->P2);
        }
    }
    ck_assert(fabs(sum - s.traced_cost) <= 1e-9 * fmax(1, sum));
    ck_assert(isfinite(s.dp_cost));
    /* the real-time query at each traced state gives that row's command
     * bit for bit, and stays at stage k anywhere inside its interval */
    for (k = 0; k + 1 < n; k++) {
        const jdt_trace_row *r = rows + k;
        jdt_command c;
        int q;
        rc = jdt_policy_query(pol, r->t, r->theta[2], r->dtheta[2], &c, &e);
        ck_assert_msg(rc == JDT_OK, "query at stage %zu: %s", k, e.message);
        ck_assert_int_eq(c.stage, (int)k);
        for (q = 0; q < 3; q++) {
            ck_assert(c.theta[q] == r->theta[q] && c.dtheta[q] == r->dtheta[q]);
            ck_assert(c.ddtheta[q] == r->ddtheta[q] && c.tau[q] == r->tau[q]);
            ck_assert(c.tau_d[q] == r->tau_d[q]);
        }
        ck_assert(fabs(c.tau3 - r->tau[2]) <= 1e-9 * fmax(1, fabs(c.tau3)));
        rc = jdt_policy_query(pol, r->t + 0.7 * dt, r->theta[2], r->dtheta[2],
                              &c, &e);
        if (rc == JDT_OK) /* the path moved on: theta3 may be infeasible */
            ck_assert_int_eq(c.stage, (int)k);
    }
    free(rows);
}

static void solve_and_check(int interp, int criterion, int profile)
{
    jdt_problem p;
    jdt_policy *pol;
    jdt_error e;
    char path[300];
    double cost0, starts[3][2];
    int m;
    small_problem(&p, interp, criterion, profile);
    snprintf(path, sizeof path, "%s/trace.jdtp", tmpdir);
    ck_assert_msg(jdt_solve(&p, path, NULL, &cost0, &e) == JDT_OK, "%s",
                  e.message);
    ck_assert_int_eq(jdt_policy_open(path, &pol, &e), JDT_OK);
    starts[0][0] = p.start_theta3;
    starts[0][1] = p.start_dtheta3;
    starts[1][0] = p.start_theta3 + 0.1;
    starts[1][1] = 0.05;
    starts[2][0] = p.start_theta3 - 0.2;
    starts[2][1] = -0.1;
    for (m = 0; m < 3; m++) {
        double c;
        ck_assert_int_eq(
            jdt_policy_cost0(pol, starts[m][0], starts[m][1], &c, NULL), JDT_OK);
        ck_assert_msg(isfinite(c), "start %d has no admissible motion", m);
        check_trace(pol, starts[m][0], starts[m][1]);
    }
    jdt_policy_close(pol);
    unlink(path);
}

START_TEST(properties)
{
    const int interp = _i & 1, criterion = (_i >> 1) & 1, profile = _i >> 2;
    solve_and_check(interp, criterion, profile);
}
END_TEST

START_TEST(query_errors)
{
    jdt_problem p;
    jdt_policy *pol;
    jdt_command c;
    jdt_error e;
    char path[300];
    small_problem(&p, JDT_INTERP_BILINEAR, JDT_CRITERION_P1, JDT_PROFILE_QUINTIC);
    snprintf(path, sizeof path, "%s/q.jdtp", tmpdir);
    ck_assert_int_eq(jdt_solve(&p, path, NULL, NULL, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_open(path, &pol, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_query(NULL, 0, 0.5, 0, &c, &e), JDT_E_NULL);
    ck_assert_int_eq(jdt_policy_query(pol, 0, 0.5, 0, NULL, &e), JDT_E_NULL);
    ck_assert_int_eq(jdt_policy_query(pol, NAN, 0.5, 0, &c, &e), JDT_E_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(e.message, "nan"));
    ck_assert_int_eq(jdt_policy_query(pol, -0.1, 0.5, 0, &c, &e), JDT_E_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(e.message, "-0.1"));
    ck_assert_int_eq(jdt_policy_query(pol, 2.0, 0.5, 0, &c, &e), JDT_E_ARGUMENT);
    ck_assert_int_eq(jdt_policy_query(pol, 0, 2.0, 0, &c, &e),
                     JDT_E_START_OUTSIDE);
    ck_assert_int_eq(jdt_policy_query(pol, 0, 0.5, 9.0, &c, &e),
                     JDT_E_START_OUTSIDE);
    /* the a1 sign-change band at t = 0 is infeasible (test-task) */
    ck_assert_int_eq(jdt_policy_query(pol, 0, 0.996, 0, &c, &e),
                     JDT_E_INFEASIBLE);
    ck_assert_ptr_nonnull(strstr(e.message, "a1"));
    ck_assert_int_eq(jdt_policy_query(pol, p.path.duration, p.start_theta3, 0,
                                      &c, &e) == JDT_OK ||
                         e.code == JDT_E_INFEASIBLE,
                     1);
    jdt_policy_close(pol);
    unlink(path);
}
END_TEST

START_TEST(roundtrip_bit_identical)
{
    jdt_problem p;
    jdt_policy *a, *b;
    jdt_trace_row *ra, *rb;
    jdt_trace_summary sa, sb;
    jdt_error e;
    char path[300];
    double cost0, c;
    size_t n;
    small_problem(&p, JDT_INTERP_BILINEAR, JDT_CRITERION_P1,
                  JDT_PROFILE_QUINTIC);
    snprintf(path, sizeof path, "%s/rt.jdtp", tmpdir);
    ck_assert_int_eq(jdt_solve(&p, path, NULL, &cost0, &e), JDT_OK);
    ck_assert_int_eq(jdt_policy_open(path, &a, &e), JDT_OK);
    ck_assert_int_eq(jdt_policy_verify(a, &e), JDT_OK);
    n = jdt_policy_stages(a);
    ck_assert_uint_eq(n, (size_t)p.grid.stages);
    ra = malloc(n * sizeof *ra);
    rb = malloc(n * sizeof *rb);
    ck_assert_int_eq(jdt_trace(a, p.start_theta3, p.start_dtheta3, ra, n, &sa,
                               &e),
                     JDT_OK);
    jdt_policy_close(a);
    ck_assert_int_eq(jdt_policy_open(path, &b, &e), JDT_OK);
    {
        jdt_problem q;
        jdt_policy_problem(b, &q, NULL);
        ck_assert(memcmp(&q, &p, sizeof p) == 0);
    }
    ck_assert_int_eq(jdt_trace(b, p.start_theta3, p.start_dtheta3, rb, n, &sb,
                               &e),
                     JDT_OK);
    ck_assert(memcmp(ra, rb, n * sizeof *ra) == 0);
    ck_assert(memcmp(&sa, &sb, sizeof sa) == 0);
    /* the stored cost-to-go is the solver's */
    ck_assert_int_eq(jdt_policy_cost0(b, p.start_theta3, p.start_dtheta3, &c,
                                      NULL),
                     JDT_OK);
    ck_assert(c == cost0 && sa.dp_cost == cost0);
    jdt_policy_close(b);
    free(ra);
    free(rb);
    unlink(path);
}
END_TEST

/* A second solve over an existing file replaces it atomically. */
START_TEST(replace_existing)
{
    jdt_problem p;
    jdt_policy *pol;
    char path[300];
    double c1, c2;
    small_problem(&p, JDT_INTERP_NEAREST, JDT_CRITERION_P1,
                  JDT_PROFILE_QUINTIC);
    snprintf(path, sizeof path, "%s/re.jdtp", tmpdir);
    ck_assert_int_eq(jdt_solve(&p, path, NULL, &c1, NULL), JDT_OK);
    p.criterion = JDT_CRITERION_P2;
    ck_assert_int_eq(jdt_solve(&p, path, NULL, &c2, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_open(path, &pol, NULL), JDT_OK);
    jdt_policy_problem(pol, &p, NULL);
    ck_assert_int_eq(p.criterion, JDT_CRITERION_P2);
    jdt_policy_close(pol);
    unlink(path);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("trace");
    TCase *tc = tcase_create("properties");
    int rc;
    test_tmpdir(tmpdir, sizeof tmpdir, "trace");
    /* _i: bit 0 interp, bit 1 criterion, bit 2 profile */
    tcase_add_loop_test(tc, properties, 0, 8);
    suite_add_tcase(s, tc);
    tc = tcase_create("file");
    tcase_add_test(tc, roundtrip_bit_identical);
    tcase_add_test(tc, query_errors);
    tcase_add_test(tc, replace_existing);
    suite_add_tcase(s, tc);
    rc = test_run(s);
    rmdir(tmpdir);
    return rc;
}
