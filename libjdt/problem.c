/*
 * problem.c - validation of a jdt_problem and the preset table.
 *
 * Presets are data: each is a jdt_problem plus the initial joint pose from
 * which the path start (its FK) and the initial theta3 are derived.
 */
#include "internal.h"

#include <string.h>

#define PI 3.14159265358979323846

typedef struct preset {
    const char *name;
    jdt_problem base;
    double start_pose[3]; /* joint angles at t = 0 */
} preset;

static const preset presets[] = {
    {"paper",
     {{{1.0, 0.8, 0.5}, {10.0, 8.0, 5.0}},
      {{0.0, 0.0}, {1.36, 1.32}, 1.01, JDT_PROFILE_QUINTIC},
      {{-PI / 2, PI / 2, 14811}, {-PI, PI, 101}, {-10.0, 10.0, 101}, 301},
      JDT_CRITERION_P1,
      JDT_INTERP_BILINEAR,
      1,
      0.0,
      0.0,
      1e-2,
      1e-3,
      0.0},
     {0.0, PI / 6, PI / 6}},
};

static const char *const preset_list[] = {"paper", NULL};

const char *const *jdt_preset_names(void) { return preset_list; }

int jdt_problem_preset(jdt_problem *p, const char *name, jdt_error *err)
{
    size_t i;
    if (!p || !name)
        return err_set(err, JDT_E_NULL, "%s is NULL", p ? "name" : "problem");
    for (i = 0; i < sizeof presets / sizeof presets[0]; i++) {
        if (strcmp(presets[i].name, name) == 0) {
            const double *q = presets[i].start_pose;
            *p = presets[i].base;
            jdt_fk(&p->robot, q, p->path.start, NULL);
            p->start_theta3 = q[2];
            p->start_dtheta3 = 0.0;
            return JDT_OK;
        }
    }
    return err_set(err, JDT_E_ARGUMENT, "preset = \"%s\": unknown (known: paper)",
                   name);
}

double problem_terminal_tol(const jdt_problem *p)
{
    return p->terminal_tol > 0.0 ? p->terminal_tol
                                 : 0.5 * axis_step(&p->grid.dtheta3);
}

static int check_axis(const jdt_axis *a, const char *name, jdt_error *err)
{
    if (!(isfinite(a->min) && isfinite(a->max) && a->min < a->max))
        return err_set(err, JDT_E_BOUNDS,
                       "grid.%s = [%.17g, %.17g]: bounds must be finite with "
                       "min < max",
                       name, a->min, a->max);
    if (a->n < 2)
        return err_set(err, JDT_E_GRID_SIZE, "grid.%s.n = %ld: must be >= 2",
                       name, (long)a->n);
    if (!(isfinite(axis_step(a)) && axis_step(a) > 0.0))
        return err_set(err, JDT_E_BOUNDS,
                       "grid.%s = [%.17g, %.17g]: step is not representable",
                       name, a->min, a->max);
    return JDT_OK;
}

/* Distance from the origin to the segment a-b. */
static double seg_min_dist(const double a[2], const double b[2])
{
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double L2 = dx * dx + dy * dy;
    double u = L2 > 0.0 ? -(a[0] * dx + a[1] * dy) / L2 : 0.0;
    if (u < 0.0)
        u = 0.0;
    if (u > 1.0)
        u = 1.0;
    return hypot(a[0] + u * dx, a[1] + u * dy);
}

int jdt_problem_validate(const jdt_problem *p, jdt_error *err)
{
    const jdt_grid *g;
    const double *l;
    int rc;
    uint64_t nodes, total;
    if (!p)
        return err_set(err, JDT_E_NULL, "problem is NULL");
    g = &p->grid;
    l = p->robot.length;
    if ((rc = jdt_robot_validate(&p->robot, err)) ||
        (rc = path_validate(&p->path, err)) ||
        (rc = check_axis(&g->theta3, "theta3", err)) ||
        (rc = check_axis(&g->dtheta3, "dtheta3", err)) ||
        (rc = check_axis(&g->tau3, "tau3", err)))
        return rc;
    if (g->stages < 2)
        return err_set(err, JDT_E_GRID_SIZE, "grid.stages = %ld: must be >= 2",
                       (long)g->stages);
    if (g->tau3.n > 32767)
        return err_set(err, JDT_E_CONTROL_COUNT,
                       "grid.tau3.n = %ld: at most 32767 controls fit an int16 "
                       "index",
                       (long)g->tau3.n);
    /* The whole file (header, nodes * stages int16, the stage-0 cost at 8
     * bytes a node, a CRC a stage, page padding) must fit a signed 64-bit
     * file offset and this platform's size_t.  Each product is checked
     * before it is formed. */
    {
        const uint64_t limit = (uint64_t)INT64_MAX < (uint64_t)SIZE_MAX
                                   ? (uint64_t)INT64_MAX
                                   : (uint64_t)SIZE_MAX;
        const uint64_t S = (uint64_t)g->stages;
        int over;
        nodes = (uint64_t)g->theta3.n * (uint64_t)g->dtheta3.n; /* < 2^62 */
        if (nodes > (uint64_t)INT32_MAX) /* node indices are int32 */
            return err_set(err, JDT_E_GRID_OVERFLOW,
                           "grid = %ld x %ld nodes a stage: at most %ld "
                           "(2^31 - 1) fit the solver's node index",
                           (long)g->theta3.n, (long)g->dtheta3.n,
                           (long)INT32_MAX);
        over = nodes > (limit - 65536u) / 10u ||
               S > (limit - 65536u - nodes * 8u) / (nodes * 2u + 4u);
        total = over ? 0 : nodes * S;
        if (over || total * 2u + nodes * 8u + S * 4u + 65536u > limit)
            return err_set(err, JDT_E_GRID_OVERFLOW,
                           "grid = %ld x %ld nodes x %ld stages: the policy "
                           "file size overflows",
                           (long)g->theta3.n, (long)g->dtheta3.n,
                           (long)g->stages);
    }
    if (p->criterion != JDT_CRITERION_P1 && p->criterion != JDT_CRITERION_P2)
        return err_set(err, JDT_E_CRITERION,
                       "criterion = %d: must be P1 (0) or P2 (1)", p->criterion);
    if (p->interp != JDT_INTERP_NEAREST && p->interp != JDT_INTERP_BILINEAR)
        return err_set(err, JDT_E_INTERP,
                       "interp = %d: must be nearest (0) or bilinear (1)",
                       p->interp);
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
    if (!(isfinite(p->terminal_tol) && p->terminal_tol >= 0.0))
        return err_set(err, JDT_E_THRESHOLD,
                       "terminal_tol = %.17g: must be finite and >= 0 (0 = half "
                       "a dtheta3 cell)",
                       p->terminal_tol);
    {
        const double reach = l[0] + l[1] + l[2];
        double inner = l[0] - l[1] - l[2];
        const double rmax = fmax(hypot(p->path.start[0], p->path.start[1]),
                                 hypot(p->path.end[0], p->path.end[1]));
        const double rmin = seg_min_dist(p->path.start, p->path.end);
        if (l[1] - l[0] - l[2] > inner)
            inner = l[1] - l[0] - l[2];
        if (l[2] - l[0] - l[1] > inner)
            inner = l[2] - l[0] - l[1];
        if (rmax > reach)
            return err_set(err, JDT_E_UNREACHABLE,
                           "path.start/path.end = (%.17g, %.17g)/(%.17g, "
                           "%.17g) reach %.17g m from the base; the arm "
                           "reaches %.17g m",
                           p->path.start[0], p->path.start[1], p->path.end[0],
                           p->path.end[1], rmax, reach);
        if (inner > 0.0 && rmin < inner)
            return err_set(err, JDT_E_UNREACHABLE,
                           "path from (%.17g, %.17g) to (%.17g, %.17g) passes "
                           "%.17g m from the base; the arm cannot come closer "
                           "than %.17g m",
                           p->path.start[0], p->path.start[1], p->path.end[0],
                           p->path.end[1], rmin, inner);
    }
    if (!isfinite(p->start_theta3) || !isfinite(p->start_dtheta3) ||
        p->start_theta3 < g->theta3.min || p->start_theta3 > g->theta3.max ||
        p->start_dtheta3 < g->dtheta3.min || p->start_dtheta3 > g->dtheta3.max)
        return err_set(err, JDT_E_START_OUTSIDE,
                       "start (theta3, dtheta3) = (%.17g, %.17g) lies outside "
                       "the grid [%.17g, %.17g] x [%.17g, %.17g]",
                       p->start_theta3, p->start_dtheta3, g->theta3.min,
                       g->theta3.max, g->dtheta3.min, g->dtheta3.max);
    {
        jdt_resolved r;
        jdt_error e;
        rc = jdt_resolve(p, 0.0, p->start_theta3, p->start_dtheta3, &r, &e);
        if (rc == JDT_E_INFEASIBLE)
            return err_set(err, JDT_E_START_INFEASIBLE,
                           "start theta3 = %.17g: %s", p->start_theta3,
                           e.message);
        if (rc)
            return err_set(err, rc, "%s", e.message);
    }
    return JDT_OK;
}
