/*
 * test-task.c - feasibility of the redundancy resolution in the paper's box.
 *
 * The joint-3 torque acts on ddtheta3 through a1 = d tau3 / d ddtheta3,
 * which changes sign inside the paper's theta3 box (README "Feasibility"):
 * the solver must see those states as infeasible, with the documented
 * threshold, rather than divide by a vanishing a1.
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

START_TEST(a1_changes_sign_in_paper_box)
{
    jdt_problem p;
    const int n = 20001;
    int i, changes = 0, sign = 0, in_band = 0;
    double lo;
    ck_assert_int_eq(jdt_problem_preset(&p, "paper", NULL), JDT_OK);
    lo = p.grid.theta3.min;
    for (i = 0; i < n; i++) {
        const double th = lo + (p.grid.theta3.max - lo) * i / (n - 1);
        jdt_resolved r;
        jdt_error e;
        const int rc = jdt_resolve(&p, 0.0, th, 0.0, &r, &e);
        int s;
        if (rc && strstr(e.message, "no inverse kinematics"))
            continue;
        s = r.a1 > 0 ? 1 : -1;
        if (sign && s != sign)
            changes++;
        sign = s;
        if (fabs(r.a1) < p.a1_min && fabs(r.sin_psi) >= p.sing_min) {
            in_band++;
            ck_assert_int_eq(rc, JDT_E_INFEASIBLE);
            ck_assert_ptr_nonnull(strstr(e.message, "a1_min"));
        }
        if (rc == JDT_OK)
            ck_assert(fabs(r.a1) >= p.a1_min && fabs(r.sin_psi) >= p.sing_min);
    }
    ck_assert_int_ge(changes, 1);
    ck_assert_int_ge(in_band, 1);
}
END_TEST

/* The paper's start: FK(0, 30 deg, 30 deg) = (1.9428, 0.8330), feasible,
 * at rest, on the initial elbow branch. */
START_TEST(paper_start)
{
    jdt_problem p;
    jdt_resolved r;
    const double d = 3.14159265358979323846 / 6;
    ck_assert_int_eq(jdt_problem_preset(&p, "paper", NULL), JDT_OK);
    ck_assert(fabs(p.path.start[0] - 1.9428203230275509) < 1e-12);
    ck_assert(fabs(p.path.start[1] - 0.8330127018922193) < 1e-12);
    ck_assert_int_eq(jdt_problem_validate(&p, NULL), JDT_OK);
    ck_assert_int_eq(jdt_resolve(&p, 0.0, p.start_theta3, 0.0, &r, NULL),
                     JDT_OK);
    ck_assert(fabs(r.theta[0]) < 1e-12 && fabs(r.theta[1] - d) < 1e-12);
    ck_assert(r.sin_psi > 0);
    ck_assert(fabs(r.dtheta[0]) < 1e-15 && fabs(r.dtheta[1]) < 1e-15);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("task");
    TCase *tc = tcase_create("feasibility");
    tcase_add_test(tc, a1_changes_sign_in_paper_box);
    tcase_add_test(tc, paper_start);
    suite_add_tcase(s, tc);
    return test_run(s);
}
