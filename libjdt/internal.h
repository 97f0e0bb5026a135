/*
 * internal.h - private declarations shared by the libjdt sources.
 *
 * Data flows one way: arm (eqs 6-11) -> task (path, redundancy resolution)
 * -> dp (backward recursion) -> policy file -> trace.  Each module has its
 * own prefix: err_, arm_, path_, task_, dp_, pf_ (policy file), crc32c_.
 */
#ifndef JDT_INTERNAL_H
#define JDT_INTERNAL_H

#include "jdt.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* Results are defined by the C expressions as written: no fused
 * multiply-add, on any compiler or CPU (the build also passes
 * -ffp-contract=off where supported). */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

/* ---- errors (status.c) ---- */
int err_set(jdt_error *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- arm model (arm.c) ---- */

/* Constants of the closed form, see README "Dynamics":
 *   D11 = d1 + 2A c2 + 2B c23 + 2C c3     D22 = d2 + 2C c3
 *   D12 = d2 +  A c2 +  B c23 + 2C c3     D23 = d3 +  C c3
 *   D13 = d3 +  B c23 +  C c3             D33 = d3                        */
typedef struct arm_coef {
    double l[3];
    double d1, d2, d3; /* Dhat11, Dhat22, Dhat33 */
    double A, B, C;    /* l1 l2 (m2/2 + m3), m3 l1 l3 / 2, m3 l2 l3 / 2 */
} arm_coef;

void arm_coef_init(arm_coef *c, const jdt_robot *r);

/* D (symmetric, 6 entries) from q2, q3. */
typedef struct arm_inertia {
    double D11, D12, D13, D22, D23, D33;
} arm_inertia;

static inline arm_inertia arm_inertia_eval(const arm_coef *k, double c2,
                                           double c3, double c23)
{
    arm_inertia D;
    const double Bc23 = k->B * c23, Cc3 = k->C * c3, Ac2 = k->A * c2;
    D.D33 = k->d3;
    D.D23 = k->d3 + Cc3;
    D.D13 = D.D23 + Bc23;
    D.D22 = k->d2 + 2.0 * Cc3;
    D.D12 = D.D22 + Ac2 + Bc23;
    D.D11 = k->d1 + 2.0 * (Ac2 + Bc23 + Cc3);
    return D;
}

/* Coriolis and centrifugal vector h(q, qd):
 *   h1 = -A s2 w2 (2 w1 + w2) - B s23 (w2 + w3)(2 w1 + w2 + w3)
 *        - C s3 w3 (2 w1 + 2 w2 + w3)
 *   h2 = (A s2 + B s23) w1^2 - C s3 w3 (2 w1 + 2 w2 + w3)
 *   h3 = B s23 w1^2 + C s3 (w1 + w2)^2                                    */
static inline void arm_bias_eval(const arm_coef *k, double s2, double s3,
                                 double s23, double w1, double w2, double w3,
                                 double h[3])
{
    const double As2 = k->A * s2, Bs23 = k->B * s23, Cs3 = k->C * s3;
    const double w12 = w1 + w2;
    const double c3term = Cs3 * w3 * (2.0 * w12 + w3);
    h[0] = -As2 * w2 * (w1 + w12) - Bs23 * (w2 + w3) * (w1 + w12 + w3) - c3term;
    h[1] = (As2 + Bs23) * w1 * w1 - c3term;
    h[2] = Bs23 * w1 * w1 + Cs3 * w12 * w12;
}

static inline void arm_mul(const arm_inertia *D, const double x[3],
                           double y[3])
{
    y[0] = D->D11 * x[0] + D->D12 * x[1] + D->D13 * x[2];
    y[1] = D->D12 * x[0] + D->D22 * x[1] + D->D23 * x[2];
    y[2] = D->D13 * x[0] + D->D23 * x[1] + D->D33 * x[2];
}

/* ---- path (path.c) ---- */
int path_validate(const jdt_path *p, jdt_error *err);
/* s, ds/dt, d2s/dt2 of the time profile at t (clamped to [0, T]). */
void path_profile(const jdt_path *p, double t, double s[3]);
void path_point(const jdt_path *p, double t, double x[2], double xd[2],
                double xdd[2]);

/* ---- task (task.c) ---- */

/* Everything at (t_k, theta3_i) that is shared by all dtheta3 nodes. */
typedef struct task_row {
    int ik;            /* the IK has a solution */
    int feasible;      /* ik, |sin psi| >= sing_min and |a1| >= a1_min */
    double theta[3];
    double sin_psi;
    double a1;         /* tau3 = a0 + a1 * alpha */
    double xd[2], xdd[2];
    double Jinv[4];    /* inverse of the dependent 2x2 Jacobian, row-major */
    double f[2];       /* ddtheta_{1,2} = g + f alpha; dtheta_{1,2} = v0 + f w3 */
    double v0[2];
    double s2, s3, s23, c2, c3, c23;
    double phi[3];     /* absolute link angles */
    double cphi[3], sphi[3]; /* their cosines and sines */
    arm_inertia D;
    double tau1[3];    /* d tau / d alpha */
    double taud1[3];   /* d tau_d / d alpha */
    /* The w3-dependent terms as quadratics in w3 (dtheta_{1,2} are affine
     * in w3 and the bias is quadratic in the velocities), evaluated by
     * task_quad: ddtheta0_{1,2}, tau0 and tau_d0 at alpha = 0 */
    double pdd[2][3];
    double ptau[3][3];
    double ptaud[3][3];
} task_row;

/* c[0] + w (c[1] + w c[2]): every path evaluates the row's quadratics in
 * w3 with this one expression (task_state_eval, kern_states), so that
 * they agree bit for bit */
static inline double task_quad(const double c[3], double w)
{
    return c[0] + w * (c[1] + w * c[2]);
}

typedef struct task_ctx {
    arm_coef arm;
    jdt_path path;
    int elbow;
    double sing_min, a1_min;
} task_ctx;

void task_ctx_init(task_ctx *c, const jdt_problem *p);
/* Fill the row at (t, theta3). Returns 1 if feasible. */
int task_row_eval(const task_ctx *c, double t, double theta3, task_row *r);

/* The path's point at t, shared by a stage's rows. */
typedef struct task_at {
    double x[2], xd[2], xdd[2];
} task_at;
void task_at_eval(const task_ctx *c, double t, task_at *a);
/* task_row_eval with the path's point a (task_at_eval) and c3, s3 =
 * cos(theta3), sin(theta3) given, bit for bit the same row; angles = 0
 * leaves theta[0..1] and phi NaN (the solver reads only their cosines and
 * sines, which come from the IK without trig). */
int task_row_eval_at(const task_ctx *c, const task_at *a, double theta3,
                     double c3, double s3, int angles, task_row *r);

/* The dtheta3-dependent part: dtheta, ddtheta0 and the affine torques. */
typedef struct task_state {
    double dtheta[3];
    double ddtheta0[3]; /* ddtheta0[2] = 0 */
    double tau0[3];
    double taud0[3];
    double a0;
} task_state;

void task_state_eval(const task_ctx *c, const task_row *r, double w3,
                     task_state *s);

/* ---- vectorised inner loops (kernel.c) ---- */

/* The grid as the cost kernel sees it. */
typedef struct kern_grid {
    const double *tau; /* control values tau3.min + u * step */
    double thmin, thmax, wmin, wmax;
    double ihth, ihw; /* 1 / step, as axis_pos rounds them */
    double dt, half_dt2;
    int32_t nth, nw;
    int interp;
    int isa;          /* KERN_ISA_*, from kern_isa() */
    /* Window minima of V_{k+1} for the AVX-512 kernel's exact pruning, or
     * NULL: W[i nw + j] = min V over nodes [i, i+KERN_WIN) x [j, j+KERN_WIN)
     * for i <= nth - KERN_WIN, j <= nw - KERN_WIN, with KERN_WIN 2 (nearest)
     * or 3 (bilinear), built row by row by kern_window(). */
    const double *W;
    double ihu;       /* 1 / tau3 step */
    /* Band minima of V_{k+1} for kern_rows, or NULL:
     * B[i nw + j] = min V over rows [i, i + brows) and columns
     * [j, j + KERN_BAND_COLS), both cut at the grid's edge, built row by
     * row by kern_band(); Vmin = min of V_{k+1} over every node. */
    const double *B, *Bn; /* Bn: the same over KERN_BAND_NARROW columns,
                             in the same allocation after B */
    double Vmin;
    double idt, ihalf_dt2; /* dp.c's reciprocals, for kern_intervals */
    int32_t brows;         /* rows of a band of B and Bn */
    double hu;             /* tau3 step: tau[u] == tau[0] + u * hu */
    int32_t nu;            /* controls */
    /* kern_rows takes the run search (AVX-512 kernel; bilinear needs C)
     * in the rows where it applies, over the band bound's survivors if B
     * is set; the other rows take the band bound (B set) or no bound */
    int runs;
    /* Vmin holds V_{k+1}'s minimum for a bound on the rows the run search
     * does not take where there are no band tables (B NULL) */
    int vlow;
    /* Cell minima of V_{k+1} for the run search with bilinear lookup:
     * C[i nw + j] = min V over nodes [i, i+1] x [j, j+1], i <= nth - 2,
     * j <= nw - 2 (kern_window with 2). */
    const double *C;
    /* Row minima of V_{k+1} for the run search's first cut, or NULL:
     * RM[l nth + i] = min V over rows [i, i + 2^l) (every column), for
     * l <= KERN_RM_TOP and i + 2^l <= nth (kern_rm_build) */
    const double *RM;
} kern_grid;

/* The row minima's top level: windows of up to 2^(KERN_RM_TOP + 1) - 1
 * rows take two reads of RM, wider ones the stage's minimum */
#define KERN_RM_TOP 5

/* The bands of kern_grid.B: the rows that the successors of a side of a
 * node's controls read lie in one band if they span at most brows rows,
 * at least KERN_BAND_ROWS (the lookup's own: 2 nearest, 3 bilinear); the
 * columns in two bands if they span at most 2 KERN_BAND_COLS (2
 * KERN_BAND_NARROW for Bn). */
#define KERN_BAND_ROWS(interp) ((interp) == JDT_INTERP_NEAREST ? 2 : 3)
#define KERN_BAND_COLS 16
#define KERN_BAND_NARROW 4

/* The rows the run search takes (kernel_avx512.c): where a node's
 * successor changes node (or cell) at most every other control, b <= 1/2
 * times a control, and its walk over nu + 1 controls stays within
 * KERN_RUNS_MAX runs (6 to spare).  dp.c samples rows with it to choose
 * the bounds. */
#define KERN_RUNS_MAX 64
/* kern_rows.rwork's doubles: 4 lane groups of KERN_RUNS_MAX runs of 32
 * doubles, and 8 to align them to 64 bytes */
#define KERN_RWORK (4 * KERN_RUNS_MAX * 32 + 8)
static inline int kern_runs_take(double b, int32_t nu)
{
    return b <= 0.5 && (double)(nu + 1) * b + 6.0 <= (double)KERN_RUNS_MAX;
}

/* The window of kern_grid.W for a lookup mode: every node one control's
 * successor reads lies in a window from the cell (bilinear) or node
 * (nearest) index of its position on each axis. */
#define KERN_WIN(interp) ((interp) == JDT_INTERP_NEAREST ? 2 : 3)

/* One node: its state, alpha = (tau3 - a0) * inv_a1, and
 * P(alpha) = q[0] + alpha (q[1] + alpha q[2]). */
typedef struct kern_node {
    double th, w, a0, inv_a1, q[3];
    double inv_A1; /* dp.c: 1 / (tau3 step * inv_a1), controls per alpha */
} kern_node;

/* For the n dtheta3 values w3v of one feasible row: a0 and the criterion's
 * q[0], q[1] (q[2] depends on the row only), bit for bit as
 * task_state_eval + criterion_quad compute them. */
void kern_states(const task_ctx *c, const task_row *r, int criterion,
                 const double *w3v, int32_t n, double *a0v, double *q0v,
                 double *q1v);
/* The reference loop over controls [lo, hi] (lo <= hi), vectorised: the
 * costs dt P + V_{k+1}(successor), +inf outside the box, bit for bit as
 * dp.c's node_cost (the portable kernel leaves them in out[lo..hi]); *best
 * gets their minimum and the result is the lowest u that reaches it, or -1
 * (with *best = +inf) if none is finite. */
int32_t kern_scan(const kern_grid *K, const double *V, const kern_node *nd,
                  int32_t lo, int32_t hi, double *out, double *best);
/* kern_scan of n nodes nd[t] over [lo[t], hi[t]] into best[t], arg[t]
 * (out: n_tau3 doubles, for the portable kernel).  The AVX-512 kernel
 * takes them in two passes (every node's first chunk and bounds, then
 * the surviving chunks) with work (16 n doubles) and mask (n words). */
void kern_scan_batch(const kern_grid *K, const double *V, const kern_node *nd,
                     const int32_t *lo, const int32_t *hi, int32_t n,
                     double *best, int32_t *arg, double *out, double *work,
                     uint32_t *mask);
/* A row's nodes for kern_rows: the row's state th, 1/a1, q[2] and
 * inv_A1 = 1 / (tau3 step * inv_a1); per node t < n, its dtheta3 w[t],
 * a0[t], q0[t], q1[t] and the controls [lo[t], hi[t]] that hold every
 * in-box one (dp.c node_interval); with kind set, only the nodes with
 * kind[t] == 1 (kern_intervals) are scanned, the others' best and arg
 * left as they are. */
typedef struct kern_rows {
    double th, inv_a1, q2, inv_A1;
    const double *w, *a0, *q0, *q1;
    const int32_t *lo, *hi, *kind;
    int32_t n;
    double *work; /* the AVX-512 kernel's: 3 (n + 7) doubles; it leaves
                     each node's surviving controls [l2, h2] and a cost
                     that every control outside them exceeds */
    /* or NULL: KERN_RWORK doubles of scratch for the AVX-512 run
     * search (nearest: a few lane groups' runs, walked before their rests) */
    double *rwork;
    double *vmin; /* or NULL: the least best[t] of the row (kern_min's)
                     where kind is NULL (every node scanned); NaN where
                     kind is set (the caller writes the other nodes) */
} kern_rows;
/* kern_scan of each node of R over [lo[t], hi[t]], into best[t], arg[t]:
 * the same minimum and lowest index as the reference loop.  Every node
 * scanned must have q2 > 0 and finite q0, q1 and interval bounds (kind 1
 * of kern_intervals; with kind NULL, the caller vouches for every node).  The AVX-512
 * kernel takes eight nodes a vector (a lane a node) and, with K->B set,
 * scans only the controls that can beat the cost at P's vertex; with
 * K->runs (and K->C, bilinear), only those of the runs of controls that
 * read one node or cell and can reach the exact cost found in the run of
 * the least bound. */
void kern_rows_scan(const kern_grid *K, const double *V, const kern_rows *R,
                    double *best, int32_t *arg, double *out);
/* dp.c node_interval for the n nodes of R (a0v[t] their a0), with the
 * same operations: kind[t] = 1 and the controls [lo[t], hi[t]] that hold
 * every in-box one; 0 if no control reaches the box (the node's cost is
 * +inf, control -1); 2 if the node is degenerate (non-finite terms, or P
 * not strictly convex: the reference loop scans it). */
void kern_intervals(const kern_grid *K, const kern_rows *R, const double *a0v,
                    int32_t n, int32_t *lo, int32_t *hi, int32_t *kind);
/* Node t of row R as a kern_node. */
static inline void kern_rows_node(const kern_rows *R, int32_t t, kern_node *nd)
{
    nd->th = R->th;
    nd->inv_a1 = R->inv_a1;
    nd->inv_A1 = R->inv_A1;
    nd->q[2] = R->q2;
    nd->w = R->w[t];
    nd->a0 = R->a0[t];
    nd->q[0] = R->q0[t];
    nd->q[1] = R->q1[t];
}
/* kern_intervals' test of the row itself: 1/a1 finite, q2 > 0 and
 * finite (where it fails every node is of kind 2). */
static inline int kern_row_ok(const kern_rows *R)
{
    return (R->inv_a1 - R->inv_a1 == 0.0) & (R->q2 > 0.0) & (R->q2 - R->q2 == 0.0);
}

/* dp.c's block-min table: DP_BLOCK x DP_BLOCK nodes a cell, ceil(nw /
 * DP_BLOCK) cells a row (node_fast's bound, the portable path's). */
#define DP_BLOCK 4
/* One node nd of p's grid (its axes, controls, stages, duration, lookup
 * and terminal tolerance) as dp.c takes it, for test-kernel: mode 0
 * node_fast, 1 the reference loop over every control (node_scan); into
 * the last stage, 2 dp_row's fast path (node_scan over terminal_span's
 * controls), 3 the reference loop.  V_{k+1}, its block minima bmin and
 * least value vmin (modes 0 and 1), the stage N-1 feasibility of the
 * theta3 nodes feas (modes 2 and 3); the minimum and its first control
 * into *best and *arg.  Returns JDT_OK, or JDT_E_NOMEM. */
int dp_node_fast_on(const jdt_problem *p, const double *V, const double *bmin, double vmin,
                    const unsigned char *feas, const kern_node *nd, int mode, double *best,
                    int32_t *arg);

/* The least of v[0..n-1], +inf if none is less (a stage's minimum), by
 * K->isa's kernel. */
double kern_min(const kern_grid *K, const double *v, int32_t n);
/* kern_grid.RM from the row minima rm[0..nth) (level 0, copied) into
 * out ((KERN_RM_TOP + 1) nth doubles). */
void kern_rm_build(const double *rm, int32_t nth, double *out);

/* The last stage's controls of a row's n nodes: arg[j] is the first u of
 * least P(alpha(tau3)) over tau3 = tmin + u hu, u = 0..nu-1 (nu <=
 * 32767), with control_alpha's and P's operations (q0v[j], q1v[j], q2),
 * as the reference loop finds it (strict <; -1 if no P is < +inf), and
 * best[j] that P. */
void kern_last_row(double tmin, double hu, int32_t nu, double inv_a1, double q2,
                   int32_t n, const double *a0v, const double *q0v, const double *q1v,
                   double *best, int16_t *arg);
/* Row i of kern_grid.B (into out) and Bn (into outn) from the stage's
 * cost-to-go V (nth x nw nodes), a band of rows rows: out[j], outn[j]
 * for j in [0, nw); tmp holds nw + KERN_BAND_COLS doubles. */
void kern_band(const double *V, int32_t nth, int32_t nw, int32_t rows,
               int32_t i, double *out, double *outn, double *tmp);
/* Row i of kern_grid.W from the stage's cost-to-go V (nw nodes a row):
 * out[j] = min V over nodes [i, i+win) x [j, j+win), j in [0, nw - win];
 * win is KERN_WIN(interp), 2 or 3. */
void kern_window(const double *V, int32_t nw, int32_t win, int32_t i,
                 double *out);

#define KERN_ISA_PORTABLE 0
#define KERN_ISA_AVX512 1
/* kernel_avx512.c's kernels on AVX2 and FMA (kernel_avx2.c) */
#define KERN_ISA_AVX2 2
/* kernel_avx512.c's kernels with each gather as eight loads
 * (kernel_avx512sg.c): the AVX-512 default on AMD CPUs */
#define KERN_ISA_AVX512SG 3
/* an ISA of the eight-lane kernels (kern_rows a lane a node, kern_scan
 * eight controls a vector) */
static inline int kern_isa_lanes8(int isa)
{
    return isa == KERN_ISA_AVX512 || isa == KERN_ISA_AVX2 || isa == KERN_ISA_AVX512SG;
}
/* The best kernel the running CPU supports (JDT_KERNEL=portable in the
 * environment is not consulted here; dp.c decides). */
int kern_isa(void);
/* Whether this build and the running CPU run the kernels of isa
 * (KERN_ISA_*). */
int kern_isa_runs(int isa);
/* The eight-lane kernels' entry points of one build (suffix sfx):
 * kern_min_sfx (kern_min's), kern_scan_sfx (kern_scan's, without out),
 * kern_scan_batch_sfx (kern_scan_batch's: work holds 16 n doubles, mask n
 * words) and kern_rows_sfx (kern_rows_scan's), each with the portable
 * kernel's results. */
#define KERN_LANES8_DECLARE(sfx)                                                        \
    double kern_min_##sfx(const double *v, int32_t n);                                  \
    int32_t kern_scan_##sfx(const kern_grid *K, const double *V, const kern_node *nd,   \
                            int32_t lo, int32_t hi, double *best);                      \
    void kern_scan_batch_##sfx(const kern_grid *K, const double *V, const kern_node *nd, \
                               const int32_t *lo, const int32_t *hi, int32_t n,         \
                               double *best, int32_t *arg, double *work, uint32_t *mask); \
    void kern_rows_##sfx(const kern_grid *K, const double *V, const kern_rows *R,        \
                         double *best, int32_t *arg);
#if defined(JDT_HAVE_AVX512_KERNEL)
/* kernel_avx512.c, and kernel_avx512sg.c (its gathers as loads) */
KERN_LANES8_DECLARE(avx512)
KERN_LANES8_DECLARE(avx512sg)
#endif
#if defined(JDT_HAVE_AVX2_KERNEL)
/* kernel_avx2.c: the same on AVX2 and FMA */
KERN_LANES8_DECLARE(avx2)
#endif

/* ---- problem (problem.c) ---- */
double problem_terminal_tol(const jdt_problem *p);

/* ---- crc32c (crc32c.c) ---- */
uint32_t crc32c(uint32_t crc, const void *buf, size_t len);
/* The same function in portable C (what crc32c uses without SSE4.2). */
uint32_t crc32c_portable(uint32_t crc, const void *buf, size_t len);

/* ---- policy file (policy.c) ---- */
typedef struct pf_writer pf_writer;
int pf_create(const char *path, const jdt_problem *p, pf_writer **out,
              jdt_error *err);
/* Pointer to stage k's slab (one of two, by k's parity: stage k + 1's
 * stays intact while k is filled), valid until the writer is gone. */
int16_t *pf_stage_begin(pf_writer *w, int32_t k, jdt_error *err, int *rc);
/* Stage k's slab to the file; stages end in decreasing k, each before a
 * checkpoint or commit that counts it, and never two at once. */
int pf_stage_end(pf_writer *w, int32_t k, jdt_error *err);
int pf_commit(pf_writer *w, const double *cost0, double cost_start,
              jdt_error *err);
void pf_abort(pf_writer *w);
/* pf_abort that keeps the partial file and checkpoint (keep = 1), for a
 * resumable cancel. */
void pf_abort_keep(pf_writer *w, int keep);
/* Record stages k..N-1 as done with V_k their cost-to-go (durably). */
int pf_checkpoint(pf_writer *w, int32_t k, const double *V, jdt_error *err);
/* Load the newest valid checkpoint of this problem: V gets V_k, slab is a
 * slab-sized buffer to verify with; returns 1 and sets *k, or 0 if there
 * is none that holds. */
int pf_resume(pf_writer *w, double *V, int16_t *slab, int32_t *k);
/* `bytes` of zeroed shared memory backed by an unlinked file beside the
 * policy (for cost-to-go tables larger than PF_SCRATCH_MIN). */
#define PF_SCRATCH_MIN ((size_t)32 << 20)
void *pf_scratch_map(pf_writer *w, size_t bytes, jdt_error *err, int *rc);
void pf_scratch_unmap(void *map, size_t bytes);
/* Fill stages in buf (two slabs, 2 slab_bytes, owned by the caller)
 * instead of a buffer of the writer's own. */
void pf_use_slab(pf_writer *w, int16_t *buf);

/* Private view of an open policy used by trace.c. */
struct jdt_policy {
    jdt_problem problem;
    void *map;
    size_t map_len;
    const int16_t *controls;
    const double *cost0;
    const uint32_t *slab_crc;
    size_t slab_elems; /* nodes per stage */
    double cost_start; /* DP cost-to-go at the problem's start */
    uint32_t crc_table_crc, cost0_crc;
    int fd; /* kept open to check the size before each access */
    task_ctx task; /* the model, for jdt_policy_query */
};

/* JDT_E_FILE_SIZE if the file behind pol is now shorter than its mapping
 * (reading it would raise SIGBUS); JDT_E_IO if it cannot be checked. */
int pf_check_size(const jdt_policy *pol, jdt_error *err);

/* ---- lookup helpers shared by dp.c and trace.c ---- */

/* Grid step of an axis. */
static inline double axis_step(const jdt_axis *a)
{
    return (a->max - a->min) / (double)(a->n - 1);
}

/* Node i of an axis: min + i * step, and exactly max for the last node
 * (min + (n-1) step may round past max). */
static inline double axis_node(const jdt_axis *a, double h, int32_t i)
{
    return i == a->n - 1 ? a->max : a->min + (double)i * h;
}

/* Position of x in cells: (x - min) * (1 / h), with the reciprocal rounded
 * once; every lookup (solver, kernel, trace, tests' oracles) uses this
 * form, so they agree on every node and cell. */
static inline double axis_pos(const jdt_axis *a, double h, double x)
{
    return (x - a->min) * (1.0 / h);
}

/* Nearest node index of x in [min, max] (caller guarantees the range, so
 * truncation equals floor after the clamp, without a libm call). */
static inline int32_t axis_nearest(const jdt_axis *a, double h, double x)
{
    int32_t i = (int32_t)(axis_pos(a, h, x) + 0.5);
    if (i > a->n - 1)
        i = a->n - 1;
    if (i < 0)
        i = 0;
    return i;
}

/* Bracketing cell of x: i0 in [0, n-2] and fraction in [0, 1]. */
static inline int32_t axis_cell(const jdt_axis *a, double h, double x,
                                double *frac)
{
    double u = axis_pos(a, h, x);
    int32_t i = (int32_t)u; /* u >= -tiny: equals floor after the clamp */
    if (i > a->n - 2)
        i = a->n - 2;
    if (i < 0)
        i = 0;
    *frac = u - (double)i;
    if (*frac < 0.0)
        *frac = 0.0;
    if (*frac > 1.0)
        *frac = 1.0;
    return i;
}

/* The model shared by solver and trace, written once so both round alike:
 * the free acceleration of control tau3 is alpha = (tau3 - a0) * (1 / a1),
 * and the integrator holds alpha constant over dt (half_dt2 = 0.5 dt^2). */
static inline double control_alpha(double tau3, double a0, double inv_a1)
{
    return (tau3 - a0) * inv_a1;
}

static inline void step_state(double th, double w, double alpha, double dt,
                              double half_dt2, double *th_next, double *w_next)
{
    *th_next = th + w * dt + alpha * half_dt2;
    *w_next = w + alpha * dt;
}

/* Quadratic P(alpha) = q[0] + alpha (q[1] + alpha q[2]) of the criterion
 * at a state, from the affine torques of its row and state. */
static inline void criterion_quad(int criterion, const task_row *r,
                                  const task_state *s, double q[3])
{
    const double *v0 = criterion == JDT_CRITERION_P1 ? s->taud0 : s->tau0;
    const double *v1 = criterion == JDT_CRITERION_P1 ? r->taud1 : r->tau1;
    q[0] = v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2];
    q[1] = 2.0 * (v0[0] * v1[0] + v0[1] * v1[1] + v0[2] * v1[2]);
    q[2] = v1[0] * v1[0] + v1[1] * v1[1] + v1[2] * v1[2];
}

/* The terminal set at stage N-1: |w| <= tol and the theta lookup of the
 * stage's node feasibility (nearest node; or both weighted bracketing
 * nodes) is feasible.  feas(ud, i) tells whether theta node i is. */
int terminal_ok(const jdt_problem *p, double hth, double tol, double th,
                double w, int (*feas)(const void *ud, int32_t i),
                const void *ud);

/* JDT_E_START_OUTSIDE (naming the state and the box) unless the finite
 * state (theta3, dtheta3) lies in the grid's box. */
int grid_check_state(const jdt_grid *g, double theta3, double dtheta3,
                     jdt_error *err);

/* Cost table lookup (row-major [n_theta][n_w]) with the inf rule: a corner
 * with zero weight is ignored, any other infinite corner gives +inf.
 * Inline: it is the solver's innermost call. */
/* Blend two values with weight fr on b; a zero weight ignores its value,
 * so an infinite neighbour only counts when it carries weight. */
static inline double lookup_blend(double a, double b, double fr)
{
    /* selects, not branches, so that the vector kernels use it too */
    double v = (1.0 - fr) * a + fr * b;
    v = fr >= 1.0 ? b : v;
    return fr <= 0.0 ? a : v;
}

static inline double lookup_cost(const double *V, const jdt_axis *ath, double hth,
                   const jdt_axis *aw, double hw, int interp, double th,
                   double w)
{
    const size_t nw = (size_t)aw->n;
    if (interp == JDT_INTERP_NEAREST) {
        const int32_t i = axis_nearest(ath, hth, th);
        const int32_t j = axis_nearest(aw, hw, w);
        return V[(size_t)i * nw + (size_t)j];
    } else {
        double fx, fy;
        const int32_t i = axis_cell(ath, hth, th, &fx);
        const int32_t j = axis_cell(aw, hw, w, &fy);
        const double *r0 = V + (size_t)i * nw + (size_t)j;
        const double *r1 = r0 + nw;
        const double a = lookup_blend(r0[0], r0[1], fy);
        const double b = lookup_blend(r1[0], r1[1], fy);
        return lookup_blend(a, b, fx);
    }
}


/* One control u of a node (thw = th + w dt): P and the successor clamped
 * into the box (xc, yc); returns whether it lies in the box.  The
 * expressions of dp.c node_cost, shared by kernel.c and runs.c. */
static inline int kern_successor(const kern_grid *K, const kern_node *nd, double thw,
                                 int32_t u, double *P, double *xc, double *yc)
{
    /* the bounds read unconditionally, so that the selects below are
     * if-converted (a load under a condition is not) */
    const double thmin = K->thmin, thmax = K->thmax, wmin = K->wmin, wmax = K->wmax;
    const double alpha = (K->tau[u] - nd->a0) * nd->inv_a1;
    const double th2 = thw + alpha * K->half_dt2;
    const double w2 = nd->w + alpha * K->dt;
    *P = nd->q[0] + alpha * (nd->q[1] + alpha * nd->q[2]);
    *xc = th2 < thmin ? thmin : th2 > thmax ? thmax : th2;
    *yc = w2 < wmin ? wmin : w2 > wmax ? wmax : w2;
    return (th2 >= thmin) & (th2 <= thmax) & (w2 >= wmin) & (w2 <= wmax);
}

/* The lookup's node (nearest: K->interp is JDT_INTERP_NEAREST, passed so
 * that a caller can hoist it out of a loop) or cell (bilinear; its lower
 * corner) of a successor clamped into the box: lookup_cost's indices. */
static inline void kern_lookup_index(const kern_grid *K, int nearest, double xc, double yc,
                                     double *ux, double *uy, int32_t *i, int32_t *j)
{
    const int32_t ilim = K->nth - (nearest ? 1 : 2), jlim = K->nw - (nearest ? 1 : 2);
    int32_t a, b;
    if (nearest) {
        a = (int32_t)((xc - K->thmin) * K->ihth + 0.5);
        b = (int32_t)((yc - K->wmin) * K->ihw + 0.5);
    } else {
        *ux = (xc - K->thmin) * K->ihth;
        *uy = (yc - K->wmin) * K->ihw;
        a = (int32_t)*ux;
        b = (int32_t)*uy;
    }
    *i = a > ilim ? ilim : a;
    *j = b > jlim ? jlim : b;
}

/* V_{k+1} at a successor clamped into the box, from its indices
 * (kern_lookup_index): lookup_cost's value. */
static inline double kern_lookup_value(const kern_grid *K, int nearest, const double *V,
                                       double ux, double uy, int32_t i, int32_t j)
{
    const int32_t nw = K->nw; /* nodes a stage < 2^31 (problem.c) */
    if (nearest) {
        return V[i * nw + j];
    } else {
        const int32_t o = i * nw + j;
        double fx = ux - (double)i, fy = uy - (double)j, a, b;
        fx = fx < 0.0 ? 0.0 : fx > 1.0 ? 1.0 : fx;
        fy = fy < 0.0 ? 0.0 : fy > 1.0 ? 1.0 : fy;
        a = lookup_blend(V[o], V[o + 1], fy);
        b = lookup_blend(V[o + nw], V[o + nw + 1], fy);
        return lookup_blend(a, b, fx);
    }
}

/* The run search in scalar C (runs.c), the default fast path where the
 * AVX-512 kernel is not: a row's constants, ok = 0 where the search does
 * not apply to the row (kern_runs_take, or slopes not finite and
 * nonzero). */
typedef struct kern_runs_row {
    double bw, bt, ibw, ibt, gw, gt; /* positions' slopes per control */
    double sg;                       /* the sign of 1/a1 */
    double dc, idc;                  /* dt P's curvature over controls */
    double a1, iq2;                  /* 1 / (1/a1), 1 / q2 */
    double mw, mt, tmag;             /* what the positions round with */
    int ok;
} kern_runs_row;
void kern_runs_row_init(const kern_grid *K, double inv_a1, double q2, kern_runs_row *r);
/* One node nd of a row r takes (r->ok) over the controls [lo, hi] that
 * hold its every in-box control (node_interval's, or every control): the reference
 * loop's minimum into *best and its lowest index (-1 if none is finite)
 * into *arg, from the runs of controls that read one node (nearest; V) or
 * cell (bilinear; K->C bounds them).  Vlow: a lower bound of V_{k+1}
 * (its minimum).  Returns 0, and leaves *best and *arg alone, where the
 * node is beyond the search (P's vertex far out, a curvature not normal,
 * positions' rounding near a control): the caller takes another path. */
int kern_runs_node(const kern_grid *K, const double *V, const kern_runs_row *r,
                   const kern_node *nd, int32_t lo, int32_t hi, double Vlow,
                   double *best, int32_t *arg);
/* kern_runs_node for the nodes of R (kern_rows: with kind set, those of
 * kind 1; with lo and hi NULL, over every control: the search then takes
 * the in-box ones from the node's own positions, every in-box control
 * lying within eps of where its real positions are in the box), every
 * set-up first, then every walk; a node the search does not take gets
 * arg[t] = -2 (best[t] unset) for the caller.
 * work: KERN_RUNS_PREP bytes a node. */
#define KERN_RUNS_PREP 192
void kern_runs_rows(const kern_grid *K, const double *V, const kern_runs_row *r,
                    const kern_rows *R, double Vlow, double *best, int32_t *arg, void *work);

#endif
