/*
 * test-dp.c - the DP against an exhaustive search over control sequences.
 *
 * On tiny random problems (a few stages, nodes and controls) the test
 * enumerates, by plain recursion without any table, every control at every
 * stage (and, in bilinear mode, every interpolation corner, which act as
 * the transition weights of a Markov chain approximation), using only the
 * public model (jdt_resolve) and its own copy of the documented stage
 * semantics (dp.c's header comment).  The solver's stage-0 cost-to-go and
 * its first control at every node must agree.  Also: thread counts give
 * byte-identical files.
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>

#include "testutil.h"

static char tmpdir[256];

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(double lo, double hi)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return lo + (hi - lo) * ((double)(z >> 11) * (1.0 / 9007199254740992.0));
}

typedef struct oracle {
    jdt_problem p;
    double hth, hw, hu, dt, tol;
    long evals;
} oracle;

/* node i: min + i h, exactly max for the last one (dp.c's invariant) */
static double node(const jdt_axis *a, double h, int i)
{
    return i == a->n - 1 ? a->max : a->min + i * h;
}

/* Feasibility of (t_k, theta) through the public API. */
static int feasible(const oracle *o, int k, double th, jdt_resolved *r)
{
    const double t =
        o->p.path.duration * (double)k / (double)(o->p.grid.stages - 1);
    return jdt_resolve(&o->p, t, th, 0.0, r, NULL) == JDT_OK;
}

static int nearest(const jdt_axis *a, double h, double x)
{
    int i = (int)floor((x - a->min) * (1.0 / h) + 0.5);
    return i > a->n - 1 ? a->n - 1 : i < 0 ? 0 : i;
}

static int cell(const jdt_axis *a, double h, double x, double *fr)
{
    double u = (x - a->min) * (1.0 / h);
    int i = (int)floor(u);
    if (i > a->n - 2)
        i = a->n - 2;
    if (i < 0)
        i = 0;
    *fr = u - i;
    if (*fr < 0)
        *fr = 0;
    if (*fr > 1)
        *fr = 1;
    return i;
}

static double W(oracle *o, int k, int i, int j, int *first);

/* Cost-to-go at a continuous successor at stage k (k >= 1). */
static double succ_cost(oracle *o, int k, double th, double w)
{
    const jdt_grid *g = &o->p.grid;
    const int N = g->stages;
    jdt_resolved r;
    if (k == N - 1) {
        if (!(fabs(w) <= o->tol))
            return INFINITY;
        if (o->p.interp == JDT_INTERP_NEAREST)
            return feasible(o, k, node(&g->theta3, o->hth,
                                       nearest(&g->theta3, o->hth, th)), &r)
                       ? 0.0
                       : INFINITY;
        else {
            double fx;
            int i = cell(&g->theta3, o->hth, th, &fx);
            if (fx < 1 && !feasible(o, k, node(&g->theta3, o->hth, i), &r))
                return INFINITY;
            if (fx > 0 && !feasible(o, k, node(&g->theta3, o->hth, i + 1), &r))
                return INFINITY;
            return 0.0;
        }
    }
    if (o->p.interp == JDT_INTERP_NEAREST)
        return W(o, k, nearest(&g->theta3, o->hth, th),
                 nearest(&g->dtheta3, o->hw, w), NULL);
    else {
        double fx, fy, a, b, v00, v01, v10, v11;
        int i = cell(&g->theta3, o->hth, th, &fx);
        int j = cell(&g->dtheta3, o->hw, w, &fy);
        /* a corner whose weight is zero is never visited */
        v00 = (fx < 1 && fy < 1) ? W(o, k, i, j, NULL) : 0;
        v01 = (fx < 1 && fy > 0) ? W(o, k, i, j + 1, NULL) : 0;
        v10 = (fx > 0 && fy < 1) ? W(o, k, i + 1, j, NULL) : 0;
        v11 = (fx > 0 && fy > 0) ? W(o, k, i + 1, j + 1, NULL) : 0;
        a = fy <= 0 ? v00 : fy >= 1 ? v01 : (1 - fy) * v00 + fy * v01;
        b = fy <= 0 ? v10 : fy >= 1 ? v11 : (1 - fy) * v10 + fy * v11;
        return fx <= 0 ? a : fx >= 1 ? b : (1 - fx) * a + fx * b;
    }
}

/* Best cost from node (i, j) at stage k < N-1 over every control sequence;
 * *first receives the best first control (-1 if none) and near-ties are
 * reported through o->evals' sibling below. */
static double tie_gap;
static double W(oracle *o, int k, int i, int j, int *first)
{
    const jdt_grid *g = &o->p.grid;
    const double t =
        o->p.path.duration * (double)k / (double)(g->stages - 1);
    const double th = node(&g->theta3, o->hth, i), w = node(&g->dtheta3, o->hw, j);
    jdt_resolved r;
    double best = INFINITY, second = INFINITY, inv_a1;
    int u, arg = -1;
    if (jdt_resolve(&o->p, t, th, w, &r, NULL) != JDT_OK) {
        if (first)
            *first = -1;
        return INFINITY;
    }
    inv_a1 = 1.0 / r.a1;
    for (u = 0; u < g->tau3.n; u++) {
        const double tau3 = g->tau3.min + u * o->hu;
        const double alpha = (tau3 - r.a0) * inv_a1;
        const double th2 = th + w * o->dt + alpha * (0.5 * o->dt * o->dt);
        const double w2 = w + alpha * o->dt;
        const double *v0 = o->p.criterion == JDT_CRITERION_P1 ? r.tau_d0 : r.tau0;
        const double *v1 = o->p.criterion == JDT_CRITERION_P1 ? r.tau_d1 : r.tau1;
        double P = 0, c;
        int q;
        o->evals++;
        if (!(th2 >= g->theta3.min && th2 <= g->theta3.max &&
              w2 >= g->dtheta3.min && w2 <= g->dtheta3.max))
            continue;
        for (q = 0; q < 3; q++)
            P += (v0[q] + v1[q] * alpha) * (v0[q] + v1[q] * alpha);
        c = o->dt * P + succ_cost(o, k + 1, th2, w2);
        if (c < best) {
            second = best;
            best = c;
            arg = u;
        } else if (c < second) {
            second = c;
        }
    }
    if (first) {
        *first = arg;
        tie_gap = isfinite(best) ? (second - best) / fmax(1.0, best) : INFINITY;
    }
    return best;
}

static void random_problem(jdt_problem *p, int interp, int criterion)
{
    double q[3];
    ck_assert_int_eq(jdt_problem_preset(p, "paper", NULL), JDT_OK);
    p->interp = interp;
    p->criterion = criterion;
    p->path.profile = urand(0, 1) < 0.5 ? JDT_PROFILE_QUINTIC : JDT_PROFILE_CUBIC;
    p->robot.length[0] = urand(0.8, 1.2);
    p->robot.length[1] = urand(0.6, 1.0);
    p->robot.length[2] = urand(0.3, 0.7);
    p->robot.mass[0] = urand(5, 15);
    p->robot.mass[1] = urand(4, 12);
    p->robot.mass[2] = urand(2, 8);
    q[0] = 0;
    q[1] = urand(0.3, 0.7);
    q[2] = urand(0.3, 0.7);
    jdt_fk(&p->robot, q, p->path.start, NULL);
    p->path.end[0] = p->path.start[0] - urand(0.02, 0.1);
    p->path.end[1] = p->path.start[1] + urand(0.02, 0.1);
    p->path.duration = urand(0.5, 1.5);
    p->grid.stages = 3 + (int)urand(0, 2);
    {
        /* box and controls scaled to the stage length, and the controls
         * centred on the torque that holds ddtheta3 = 0 at the start, so that
         * a fair share of the tiny problems have finite optima */
        const double dt = p->path.duration / (p->grid.stages - 1);
        const double wmax = urand(0.1, 0.5);
        const double thw = urand(0.5, 1.5) * wmax * dt * 2;
        jdt_resolved r;
        double s;
        p->grid.theta3.min = q[2] - thw * urand(0.3, 1.0);
        p->grid.theta3.max = q[2] + thw * urand(0.3, 1.0);
        p->grid.theta3.n = 3 + (int)urand(0, 4);
        p->grid.dtheta3.min = -wmax * urand(0.6, 1.0);
        p->grid.dtheta3.max = wmax * urand(0.6, 1.0);
        p->grid.dtheta3.n = 3 + (int)urand(0, 3);
        p->start_theta3 = q[2];
        ck_assert_int_eq(jdt_resolve(p, 0.0, q[2], 0.0, &r, NULL), JDT_OK);
        s = fabs(r.a1) * urand(0.5, 2.0) * wmax / dt;
        p->grid.tau3.min = r.a0 - s * urand(0.5, 1.0);
        p->grid.tau3.max = r.a0 + s * urand(0.5, 1.0);
        p->grid.tau3.n = 3 + (int)urand(0, 4);
        /* in some problems a singularity margin just below the start's
         * makes part of the box infeasible */
        if (urand(0, 1) < 0.4)
            p->sing_min = fabs(r.sin_psi) * urand(0.97, 0.999);
    }
    p->start_theta3 = q[2];
    p->start_dtheta3 = 0.0;
    /* a terminal set wide enough that some motions are admissible */
    p->terminal_tol = urand(0.0, 1.0) < 0.3 ? 0.0 : p->grid.dtheta3.max;
}

static void run_case(int interp, int criterion, int *finite_nodes,
                     int *unsolvable)
{
    jdt_problem p;
    oracle o;
    jdt_error e;
    jdt_policy *pol;
    const int16_t *ctrl;
    int32_t dims[3];
    char path[300];
    double cost0;
    int i, j, rc;

    random_problem(&p, interp, criterion);
    snprintf(path, sizeof path, "%s/dp.jdtp", tmpdir);
    rc = jdt_solve(&p, path, NULL, &cost0, &e);
    if (rc == JDT_E_NO_SOLUTION) {
        (*unsolvable)++;
        return;
    }
    ck_assert_msg(rc == JDT_OK, "solve: %s", e.message);
    ck_assert_int_eq(jdt_policy_open(path, &pol, &e), JDT_OK);
    ck_assert_int_eq(jdt_policy_controls(pol, &ctrl, dims, NULL), JDT_OK);

    memset(&o, 0, sizeof o);
    o.p = p;
    o.hth = (p.grid.theta3.max - p.grid.theta3.min) / (p.grid.theta3.n - 1);
    o.hw = (p.grid.dtheta3.max - p.grid.dtheta3.min) / (p.grid.dtheta3.n - 1);
    o.hu = (p.grid.tau3.max - p.grid.tau3.min) / (p.grid.tau3.n - 1);
    o.dt = p.path.duration / (p.grid.stages - 1);
    o.tol = p.terminal_tol > 0 ? p.terminal_tol : 0.5 * o.hw;

    for (i = 0; i < p.grid.theta3.n; i++) {
        for (j = 0; j < p.grid.dtheta3.n; j++) {
            const double th = node(&p.grid.theta3, o.hth, i);
            const double w = node(&p.grid.dtheta3, o.hw, j);
            int first;
            double best = W(&o, 0, i, j, &first), lib;
            /* the DP's cost-to-go at this node, read through the API with
             * the same lookup the oracle uses at the start state */
            ck_assert_int_eq(jdt_policy_cost0(pol, th, w, &lib, NULL), JDT_OK);
            if (interp == JDT_INTERP_NEAREST) {
                if (isinf(best))
                    ck_assert_msg(isinf(lib), "node (%d,%d): DP %g, search inf",
                                  i, j, lib);
                else
                    ck_assert_msg(fabs(lib - best) <= 1e-10 * fmax(1.0, best),
                                  "node (%d,%d): DP %.17g, search %.17g", i, j,
                                  lib, best);
            }
            if (tie_gap > 1e-9)
                ck_assert_msg(ctrl[(size_t)i * dims[2] + j] == first,
                              "node (%d,%d) first control: DP %d, search %d", i,
                              j, ctrl[(size_t)i * dims[2] + j], first);
            *finite_nodes += isfinite(best);
        }
    }
    /* the cost-to-go at the start, in both modes */
    {
        double fx, fy, a, b, v[4];
        const double th = p.start_theta3, w = p.start_dtheta3;
        if (interp == JDT_INTERP_NEAREST) {
            a = W(&o, 0, nearest(&p.grid.theta3, o.hth, th),
                  nearest(&p.grid.dtheta3, o.hw, w), NULL);
        } else {
            int ci = cell(&p.grid.theta3, o.hth, th, &fx);
            int cj = cell(&p.grid.dtheta3, o.hw, w, &fy);
            v[0] = (fx < 1 && fy < 1) ? W(&o, 0, ci, cj, NULL) : 0;
            v[1] = (fx < 1 && fy > 0) ? W(&o, 0, ci, cj + 1, NULL) : 0;
            v[2] = (fx > 0 && fy < 1) ? W(&o, 0, ci + 1, cj, NULL) : 0;
            v[3] = (fx > 0 && fy > 0) ? W(&o, 0, ci + 1, cj + 1, NULL) : 0;
            a = fy <= 0 ? v[0] : fy >= 1 ? v[1] : (1 - fy) * v[0] + fy * v[1];
            b = fy <= 0 ? v[2] : fy >= 1 ? v[3] : (1 - fy) * v[2] + fy * v[3];
            a = fx <= 0 ? a : fx >= 1 ? b : (1 - fx) * a + fx * b;
        }
        ck_assert_msg(fabs(cost0 - a) <= 1e-10 * fmax(1.0, a),
                      "start: DP %.17g, search %.17g", cost0, a);
    }
    jdt_policy_close(pol);
    unlink(path);
}

static void run_mode(int interp)
{
    int n, finite_nodes = 0, unsolvable = 0;
    for (n = 0; n < 150; n++)
        run_case(interp, n % 2 ? JDT_CRITERION_P2 : JDT_CRITERION_P1,
                 &finite_nodes, &unsolvable);
    fprintf(stderr, "%s: 150 problems, %d without a solution, %d finite nodes\n",
            interp ? "bilinear" : "nearest", unsolvable, finite_nodes);
    /* the random problems must exercise finite optima, not only +inf */
    ck_assert_int_gt(finite_nodes, 100);
}

START_TEST(exhaustive_nearest) { run_mode(JDT_INTERP_NEAREST); }
END_TEST

START_TEST(exhaustive_bilinear) { run_mode(JDT_INTERP_BILINEAR); }
END_TEST

/* Unsolvable start: the DP refuses, and the search agrees it is +inf. */
START_TEST(no_solution_agrees)
{
    int n, seen = 0;
    for (n = 0; n < 200 && seen < 3; n++) {
        jdt_problem p;
        jdt_error e;
        char path[300];
        random_problem(&p, n % 2, JDT_CRITERION_P1);
        p.terminal_tol = 1e-9;
        snprintf(path, sizeof path, "%s/none.jdtp", tmpdir);
        if (jdt_solve(&p, path, NULL, NULL, &e) == JDT_E_NO_SOLUTION) {
            seen++;
            ck_assert_int_ne(access(path, F_OK), 0);
        } else {
            unlink(path);
        }
    }
    ck_assert_int_gt(seen, 0);
}
END_TEST

/* Cost-to-go tables in a file-backed scratch mapping (the large-grid
 * path) give the same bytes as in memory, and leave no file behind. */
START_TEST(scratch_mapping_same_bytes)
{
    jdt_problem p;
    char pa[300], pb[300];
    unsigned char *a, *b;
    long la, lb;
    DIR *d;
    struct dirent *de;
    int files = 0, m;
    /* the defaults, the run search with and without the band bound
     * (bilinear: with the cell minima), and the portable kernel (the run
     * search in scalar C, with the band tables and the cell minima), on the
     * paper's grid shape and on a coarse one where the run search takes
     * rows */
    static const char *const kern[4] = {NULL, "both", "runs", "portable"};
    snprintf(pa, sizeof pa, "%s/mem.jdtp", tmpdir);
    snprintf(pb, sizeof pb, "%s/map.jdtp", tmpdir);
    for (m = 0; m < 8; m++) {
        jdt_problem_preset(&p, "paper", NULL);
        p.grid.theta3.n = m < 4 ? 741 : 149;
        p.grid.dtheta3.n = m < 4 ? 101 : 21;
        p.grid.stages = 12;
        p.terminal_tol = 1.0;
        unsetenv("JDT_KERNEL");
        if (kern[m % 4])
            setenv("JDT_KERNEL", kern[m % 4], 1);
        unsetenv("JDT_SCRATCH_MIN");
        ck_assert_int_eq(jdt_solve(&p, pa, NULL, NULL, NULL), JDT_OK);
        setenv("JDT_SCRATCH_MIN", "1", 1);
        ck_assert_int_eq(jdt_solve(&p, pb, NULL, NULL, NULL), JDT_OK);
        unsetenv("JDT_SCRATCH_MIN");
        unsetenv("JDT_KERNEL");
        ck_assert_int_eq(test_read_file(pa, &a, &la), 0);
        ck_assert_int_eq(test_read_file(pb, &b, &lb), 0);
        ck_assert_msg(la == lb && memcmp(a, b, (size_t)la) == 0,
                      "grid %d, kernel %s: the scratch mapping changes the bytes",
                      m / 4, kern[m % 4] ? kern[m % 4] : "default");
        free(a);
        free(b);
    }
    d = opendir(tmpdir);
    ck_assert_ptr_nonnull(d);
    while ((de = readdir(d)))
        files += de->d_name[0] != '.' || (strcmp(de->d_name, ".") &&
                                          strcmp(de->d_name, ".."));
    closedir(d);
    ck_assert_int_eq(files, 2); /* the two policies, no scratch left */
    unlink(pa);
    unlink(pb);
}
END_TEST

START_TEST(threads_bit_identical)
{
    static const int threads[3] = {1, 2, 8};
    unsigned char *ref = NULL;
    long ref_len = 0;
    int m;
    for (m = 0; m < 3; m++) {
        jdt_problem p;
        jdt_solve_options o;
        jdt_error e;
        char path[300];
        unsigned char *buf;
        long len;
        jdt_problem_preset(&p, "paper", NULL);
        p.grid.theta3.n = 151;
        p.grid.dtheta3.n = 31;
        p.grid.tau3.n = 31;
        p.grid.stages = 31;
        jdt_solve_options_init(&o);
        o.threads = threads[m];
        snprintf(path, sizeof path, "%s/t%d.jdtp", tmpdir, threads[m]);
        ck_assert_msg(jdt_solve(&p, path, &o, NULL, &e) == JDT_OK, "%s",
                      e.message);
        ck_assert_int_eq(test_read_file(path, &buf, &len), 0);
        if (!ref) {
            ref = buf;
            ref_len = len;
        } else {
            ck_assert_int_eq(len, ref_len);
            ck_assert_msg(memcmp(buf, ref, (size_t)len) == 0,
                          "%d threads differ from 1", threads[m]);
            free(buf);
        }
        unlink(path);
    }
    free(ref);
}
END_TEST

/* The pruned solver writes the same bytes as the reference loop over every
 * control, on random grids where controls hit the bounds, successors leave
 * the box and part of the box is infeasible. */
/* Fast-path variants: 0 the defaults (on AVX-512 or AVX2, a lane a node with the
 * run search and/or the band bound as dp.c picks), 1 the portable kernel
 * (the run search in scalar C, runs.c, and node_fast's block bound where
 * it does not apply), 9 node_fast's block bound alone (JDT_KERNEL=blocks),
 * 2 a lane a node without any bound, 3 the node-by-node eight-lane kernel
 * (chunks) with its default pruning, 4 the same with its pruning the other
 * way round for this lookup, 5 the band bound alone, 6 the run search
 * alone, 7 the run search over the band bound's survivors, 8 the run
 * search alone with the row minima in its first cut switched (off in
 * nearest mode, where they are the default, on in bilinear mode), 10 the
 * defaults with the eight-lane kernels on AVX2 (kernel_avx2.c) where the
 * CPU has AVX-512 too (elsewhere the same as 0, or 1 without AVX2), 11
 * and 12 the defaults with the AVX-512 kernels' gathers by VGATHER
 * (kernel_avx512.c) and as loads (kernel_avx512sg.c), one of them the
 * CPU's default (elsewhere the same as 0).  Without AVX-512, 0 and 2-8
 * run the AVX2 build where the CPU has AVX2 and FMA, the portable kernel
 * where it does not. */
#define NKERNELS 13
static const char *const kernel_names[NKERNELS] = {
    "best", "portable", "lanes, no bound", "chunks", "chunks, pruning switched",
    "lanes, band bound", "lanes, run search", "lanes, both", "lanes, run search, row minima switched",
    "portable, block bound", "lanes on AVX2", "AVX-512, VGATHER", "AVX-512, gathers as loads"};
static void set_kernel(int kern, int interp)
{
    unsetenv("JDT_KERNEL");
    unsetenv("JDT_PRUNE");
    unsetenv("JDT_RUNS_RM");
    if (kern == 1)
        setenv("JDT_KERNEL", "portable", 1);
    if (kern == 2)
        setenv("JDT_PRUNE", "0", 1);
    if (kern == 3 || kern == 4)
        setenv("JDT_KERNEL", "nodes", 1);
    if (kern == 4)
        setenv("JDT_PRUNE", interp == JDT_INTERP_NEAREST ? "1" : "0", 1);
    if (kern == 5)
        setenv("JDT_KERNEL", "band", 1);
    if (kern == 6)
        setenv("JDT_KERNEL", "runs", 1);
    if (kern == 7)
        setenv("JDT_KERNEL", "both", 1);
    if (kern == 9)
        setenv("JDT_KERNEL", "blocks", 1);
    if (kern == 10)
        setenv("JDT_KERNEL", "avx2", 1);
    if (kern == 11)
        setenv("JDT_KERNEL", "avx512", 1);
    if (kern == 12)
        setenv("JDT_KERNEL", "avx512sg", 1);
    if (kern == 8) {
        setenv("JDT_KERNEL", "runs", 1);
        setenv("JDT_RUNS_RM", interp == JDT_INTERP_NEAREST ? "0" : "1", 1);
    }
}

/* long: problems of 8 to 20 stages on grids of several block-min cells
 * each way (node_fast's block bound, dp.c's DP_BLOCK 4, decides where the
 * run search does not take the row: JDT_KERNEL=blocks, and the portable
 * build's other rows), with terminal sets from none to the whole box */
static void fast_vs_reference(int interp, int n, int longp)
{
    int m, solved = 0, coarse = 0;
    for (m = 0; m < n; m++) {
        jdt_problem p;
        jdt_solve_options o;
        jdt_error e;
        char pa[300], pb[300];
        unsigned char *a = NULL, *b = NULL;
        long la, lb;
        int ra, rb, kern;
        double tmin, tmax;
        random_problem(&p, interp, m % 2 ? JDT_CRITERION_P2 : JDT_CRITERION_P1);
        /* finer than the exhaustive-search problems: more nodes and
         * controls, so that pruning has something to prune */
        p.grid.theta3.n = 5 + (int)urand(0, 40);
        p.grid.dtheta3.n = 3 + (int)urand(0, 30);
        p.grid.tau3.n = 2 + (int)urand(0, 80);
        p.terminal_tol = p.grid.dtheta3.max; /* mostly solvable */
        tmin = p.grid.tau3.min;
        tmax = p.grid.tau3.max;
        {
            /* controls that cover the torque holding ddtheta3 = 0 at the
             * start's theta3 at every stage, plus a margin */
            int k;
            double lo = p.grid.tau3.min, hi = p.grid.tau3.max;
            for (k = 0; k < p.grid.stages; k++) {
                jdt_resolved r;
                const double t = p.path.duration * k / (p.grid.stages - 1);
                if (jdt_resolve(&p, t, p.start_theta3, 0.0, &r, NULL) == JDT_OK) {
                    lo = fmin(lo, r.a0 - 0.1 * fabs(r.a0) - 0.01);
                    hi = fmax(hi, r.a0 + 0.1 * fabs(r.a0) + 0.01);
                }
            }
            p.grid.tau3.min = lo;
            p.grid.tau3.max = hi;
        }
        if (longp) {
            const double r = urand(0, 1);
            p.grid.stages = 8 + (int)urand(0, 13);
            p.grid.theta3.n = 12 + (int)urand(0, 40);
            p.grid.dtheta3.n = 8 + (int)urand(0, 24);
            p.grid.tau3.n = 10 + (int)urand(0, 60);
            p.terminal_tol = r < 0.3 ? 0.0
                             : r < 0.6 ? 0.5 * (p.grid.dtheta3.max - p.grid.dtheta3.min) /
                                             (p.grid.dtheta3.n - 1)
                                       : p.grid.dtheta3.max;
        } else if (m % 3 == 2) {
            /* a coarse box: each successor's node changes only every few
             * controls (the run search's case) */
            p.grid.theta3.n = 3 + (int)urand(0, 8);
            p.grid.dtheta3.n = 3 + (int)urand(0, 5);
            p.grid.tau3.n = 20 + (int)urand(0, 60);
            p.grid.tau3.min = tmin;
            p.grid.tau3.max = tmax;
        } else if (urand(0, 1) < 0.5) {
            /* wide control bounds: many successors leave the box */
            p.grid.tau3.min -= urand(0, 20);
            p.grid.tau3.max += urand(0, 20);
        }
        snprintf(pa, sizeof pa, "%s/fast.jdtp", tmpdir);
        snprintf(pb, sizeof pb, "%s/ref.jdtp", tmpdir);
        jdt_solve_options_init(&o);
        o.method = JDT_SOLVE_REFERENCE;
        rb = jdt_solve(&p, pb, &o, NULL, &e);
        /* the fast path with each variant of set_kernel: all must write
         * the reference's bytes */
        for (kern = 0; kern < NKERNELS; kern++) {
            set_kernel(kern, interp);
            o.method = JDT_SOLVE_FAST;
            ra = jdt_solve(&p, pa, &o, NULL, &e);
            set_kernel(0, interp);
            ck_assert_int_eq(ra, rb);
            if (ra == JDT_OK) {
                solved += kern == 0;
                coarse += kern == 0 && m % 3 == 2;
                ck_assert_int_eq(test_read_file(pa, &a, &la), 0);
                ck_assert_int_eq(test_read_file(pb, &b, &lb), 0);
                ck_assert_int_eq(la, lb);
                ck_assert_msg(memcmp(a, b, (size_t)la) == 0,
                              "problem %d (%s, %s kernel): fast and reference "
                              "files differ",
                              m, interp ? "bilinear" : "nearest",
                              kernel_names[kern]);
                free(a);
                free(b);
            }
        }
        unlink(pa);
        unlink(pb);
    }
    fprintf(stderr, "fast vs reference (%s%s): %d problems, %d solvable, %d of them "
                    "coarse\n",
            interp ? "bilinear" : "nearest", longp ? ", long" : "", n, solved, coarse);
    ck_assert_int_gt(solved, n / 4);
    if (!longp)
        ck_assert_int_gt(coarse, n / 20);
}

START_TEST(fast_equals_reference_nearest) { fast_vs_reference(0, 120, 0); }
END_TEST

START_TEST(fast_equals_reference_bilinear) { fast_vs_reference(1, 120, 0); }
END_TEST

START_TEST(fast_equals_reference_long) { fast_vs_reference(_i, 20, 1); }
END_TEST

/* The paper's grid shape at a few stages: fast and reference agree. */
START_TEST(fast_equals_reference_paper_rows)
{
    int interp;
    for (interp = 0; interp < 2; interp++) {
        jdt_problem p;
        jdt_solve_options o;
        int kern;
        char pa[300], pb[300];
        unsigned char *a, *b;
        long la, lb;
        jdt_problem_preset(&p, "paper", NULL);
        p.interp = interp;
        p.grid.theta3.n = 1481;
        p.grid.stages = 8;
        p.terminal_tol = 1.0;
        snprintf(pa, sizeof pa, "%s/pf.jdtp", tmpdir);
        snprintf(pb, sizeof pb, "%s/pr.jdtp", tmpdir);
        jdt_solve_options_init(&o);
        o.method = JDT_SOLVE_REFERENCE;
        ck_assert_int_eq(jdt_solve(&p, pb, &o, NULL, NULL), JDT_OK);
        for (kern = 0; kern < NKERNELS; kern++) {
            set_kernel(kern, interp);
            o.method = JDT_SOLVE_FAST;
            ck_assert_int_eq(jdt_solve(&p, pa, &o, NULL, NULL), JDT_OK);
            set_kernel(0, interp);
            ck_assert_int_eq(test_read_file(pa, &a, &la), 0);
            ck_assert_int_eq(test_read_file(pb, &b, &lb), 0);
            ck_assert(la == lb && memcmp(a, b, (size_t)la) == 0);
            free(a);
            free(b);
        }
        unlink(pa);
        unlink(pb);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("dp");
    TCase *tc = tcase_create("exhaustive");
    int rc;
    test_tmpdir(tmpdir, sizeof tmpdir, "dp");
    tcase_add_test(tc, exhaustive_nearest);
    tcase_add_test(tc, exhaustive_bilinear);
    tcase_add_test(tc, no_solution_agrees);
    suite_add_tcase(s, tc);
    tc = tcase_create("fast");
    tcase_add_test(tc, fast_equals_reference_nearest);
    tcase_add_test(tc, fast_equals_reference_bilinear);
    tcase_add_loop_test(tc, fast_equals_reference_long, 0, 2);
    tcase_add_test(tc, fast_equals_reference_paper_rows);
    tcase_add_test(tc, scratch_mapping_same_bytes);
    suite_add_tcase(s, tc);
    tc = tcase_create("threads");
    tcase_add_test(tc, threads_bit_identical);
    suite_add_tcase(s, tc);
    rc = test_run(s);
    rmdir(tmpdir);
    return rc;
}
