/*
 * jdt.h - libjdt public API.
 *
 * libjdt plans the globally optimal joint motion of a redundant 3R planar arm
 * whose tip follows a straight line, minimising the joint disturbance torque
 * (JDT) seen by independent-joint controllers, by dynamic programming over
 * (theta3, dtheta3) with joint-3 torque as the control.
 *
 * Conventions
 *  - SI units, radians. Joint angles are relative (theta2 is measured from
 *    link 1, theta3 from link 2). The arm moves in a horizontal plane.
 *  - Every function returns 0 (JDT_OK) or a negative jdt_status.  Each takes an
 *    optional `jdt_error *err` (may be NULL) that, on failure, receives the
 *    code and a message naming the offending field and value.  There is no global error
 *    state; every function is thread-safe on distinct outputs, and a
 *    jdt_policy may be read from many threads at once.
 *  - Arrays of 3-vectors are row-major: element i of joint j is a[3*i + j].
 *
 * The C99 header is the whole contract: the tools and language bindings use
 * nothing else.
 */
#ifndef JDT_H
#define JDT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(JDT_BUILDING) && defined(__GNUC__) && __GNUC__ >= 4
#define JDT_EXPORT __attribute__((visibility("default")))
#else
#define JDT_EXPORT
#endif

#define JDT_VERSION_MAJOR 0
#define JDT_VERSION_MINOR 1
#define JDT_VERSION_PATCH 0

/* ------------------------------------------------------------------------ */
/* Errors                                                                    */
/* ------------------------------------------------------------------------ */

/* X(name, value, description).  One table generates the enum and
 * jdt_strerror(); values are stable ABI. */
#define JDT_STATUS_MAP(X)                                                     \
    X(OK, 0, "success")                                                       \
    X(E_NULL, -1, "a required pointer argument is NULL")                      \
    X(E_NOMEM, -2, "out of memory")                                           \
    X(E_LENGTH, -3, "link length is not finite and positive")                 \
    X(E_MASS, -4, "link mass is not finite and positive")                     \
    X(E_DURATION, -5, "path duration is not finite and positive")             \
    X(E_PROFILE, -6, "unknown time profile")                                  \
    X(E_POINT, -7, "path end point is not finite")                            \
    X(E_BOUNDS, -8, "grid bounds are not finite or not increasing")           \
    X(E_GRID_SIZE, -9, "grid size is below 2")                                \
    X(E_GRID_OVERFLOW, -10, "grid sizes overflow the addressable size")       \
    X(E_CONTROL_COUNT, -11, "more controls than an int16 index can address")  \
    X(E_CRITERION, -12, "unknown criterion")                                  \
    X(E_INTERP, -13, "unknown lookup mode")                                   \
    X(E_THRESHOLD, -14, "feasibility threshold is not finite and positive")   \
    X(E_ELBOW, -15, "elbow branch must be +1 or -1")                          \
    X(E_START_OUTSIDE, -16, "initial state lies outside the grid")            \
    X(E_START_INFEASIBLE, -17, "initial state is infeasible")                 \
    X(E_UNREACHABLE, -18, "the path leaves the reachable workspace")          \
    X(E_NO_SOLUTION, -19, "no admissible motion from the initial state")      \
    X(E_INFEASIBLE, -20, "state is infeasible")                               \
    X(E_STAGE, -21, "stage index out of range")                               \
    X(E_CANCELLED, -22, "cancelled by the progress callback")                 \
    X(E_CREATE, -23, "cannot create the output file")                         \
    X(E_NOSPACE, -24, "not enough space for the output file")                 \
    X(E_IO, -25, "input/output error")                                        \
    X(E_OPEN, -26, "cannot open the policy file")                             \
    X(E_NOT_POLICY, -27, "not a libjdt policy file")                          \
    X(E_VERSION, -28, "policy file has an unsupported major version")         \
    X(E_ENDIAN, -29, "policy file was written with another byte order")       \
    X(E_HEADER_CRC, -30, "policy file header checksum mismatch")              \
    X(E_FILE_SIZE, -31, "policy file size disagrees with its header")         \
    X(E_HEADER_FIELD, -32, "policy file header holds an invalid field")       \
    X(E_INCOMPLETE, -33, "policy file is from an incomplete solve")           \
    X(E_SLAB_CRC, -34, "policy stage checksum mismatch")                      \
    X(E_ARGUMENT, -35, "invalid argument")                                    \
    X(E_THREADS, -36, "invalid thread count")                                 \
    X(E_BUSY, -37, "another solve is writing the same file")

typedef enum jdt_status {
#define JDT__ENUM(name, value, text) JDT_##name = value,
    JDT_STATUS_MAP(JDT__ENUM)
#undef JDT__ENUM
    JDT__STATUS_END = -38
} jdt_status;

/* Per-call error report.  Pass NULL if only the return code is wanted. */
typedef struct jdt_error {
    int code;           /* the jdt_status returned */
    char message[320];  /* NUL-terminated; names the field and the value */
} jdt_error;

/* Static description of a status code ("unknown error" for others). */
JDT_EXPORT const char *jdt_strerror(int code);

/* Symbolic name of a status code ("JDT_E_MASS"), or NULL if unknown. */
JDT_EXPORT const char *jdt_status_name(int code);

/* Library version string, "MAJOR.MINOR.PATCH". */
JDT_EXPORT const char *jdt_version(void);

/* ------------------------------------------------------------------------ */
/* Problem description (plain data)                                          */
/* ------------------------------------------------------------------------ */

/* Uniform rods: centre of mass at l/2, inertia m l^2 / 12 about it. */
typedef struct jdt_robot {
    double length[3]; /* m, finite and > 0 */
    double mass[3];   /* kg, finite and > 0 */
} jdt_robot;

typedef enum jdt_profile {
    JDT_PROFILE_QUINTIC = 0, /* s = 10 u^3 - 15 u^4 + 6 u^5 (minimum jerk) */
    JDT_PROFILE_CUBIC = 1    /* s = 3 u^2 - 2 u^3 */
} jdt_profile;

/* Straight tip line start -> end, s(t/duration) along it, rest to rest. */
typedef struct jdt_path {
    double start[2]; /* m */
    double end[2];   /* m */
    double duration; /* s, finite and > 0 */
    int profile;     /* jdt_profile */
} jdt_path;

/* A uniform axis: node i is min + i * (max - min) / (n - 1). */
typedef struct jdt_axis {
    double min;
    double max;
    int32_t n; /* >= 2 */
} jdt_axis;

typedef struct jdt_grid {
    jdt_axis theta3;  /* rad */
    jdt_axis dtheta3; /* rad/s */
    jdt_axis tau3;    /* N m, the controls; n <= 32767 */
    int32_t stages;   /* N >= 2; stage k at t_k = k * duration / (N - 1) */
} jdt_grid;

typedef enum jdt_criterion {
    JDT_CRITERION_P1 = 0, /* |tau_d|^2 */
    JDT_CRITERION_P2 = 1  /* |tau|^2 */
} jdt_criterion;

typedef enum jdt_interp {
    JDT_INTERP_NEAREST = 0, /* next-stage cost at the nearest node (paper) */
    JDT_INTERP_BILINEAR = 1 /* bilinear in (theta3, dtheta3); default */
} jdt_interp;

typedef struct jdt_problem {
    jdt_robot robot;
    jdt_path path;
    jdt_grid grid;
    int criterion;        /* jdt_criterion */
    int interp;           /* jdt_interp */
    int elbow;            /* +1 or -1: sign of sin(psi), see jdt_ik() */
    double start_theta3;  /* rad, initial state of the DP back-trace */
    double start_dtheta3; /* rad/s */
    /* Feasibility thresholds (see README "Feasibility"):
     *   |sin(psi)| >= sing_min  (dependent-joint Jacobian far from singular)
     *   |a1| >= a1_min          (kg m^2: tau3 acts on ddtheta3) */
    double sing_min;
    double a1_min;
    /* Terminal set |dtheta3(T)| <= terminal_tol (rad/s).  0 means half a
     * dtheta3 cell. */
    double terminal_tol;
} jdt_problem;

/* Fill *p with a named preset ("paper": the paper's Table 1 and task with a
 * quintic profile, bilinear lookup, criterion P1).
 * Errors: JDT_E_NULL, JDT_E_ARGUMENT (unknown preset name). */
JDT_EXPORT int jdt_problem_preset(jdt_problem *p, const char *name,
                                  jdt_error *err);

/* Names of the presets, NULL-terminated. */
JDT_EXPORT const char *const *jdt_preset_names(void);

/* Validate every field of *p.
 * Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS, JDT_E_DURATION, JDT_E_PROFILE,
 * JDT_E_POINT, JDT_E_BOUNDS, JDT_E_GRID_SIZE, JDT_E_GRID_OVERFLOW,
 * JDT_E_CONTROL_COUNT, JDT_E_CRITERION, JDT_E_INTERP, JDT_E_THRESHOLD,
 * JDT_E_ELBOW, JDT_E_START_OUTSIDE, JDT_E_START_INFEASIBLE,
 * JDT_E_UNREACHABLE (the tip line leaves the annulus the arm can reach). */
JDT_EXPORT int jdt_problem_validate(const jdt_problem *p, jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Arm model (eqs 6-11 of the paper, corrected)                              */
/* ------------------------------------------------------------------------ */

/* Validate a robot. Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS. */
JDT_EXPORT int jdt_robot_validate(const jdt_robot *r, jdt_error *err);

/* Inertia matrix D(q), row-major 3x3.
 * Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS, JDT_E_ARGUMENT (non-finite q). */
JDT_EXPORT int jdt_inertia(const jdt_robot *r, const double q[3],
                           double D[9], jdt_error *err);

/* Constant inertias Dhat_ii (eqs 6-8). Errors: as jdt_robot_validate(). */
JDT_EXPORT int jdt_constant_inertia(const jdt_robot *r, double Dhat[3],
                                    jdt_error *err);

/* For n states: tau = D(q) qdd + h(q, qd) and the joint disturbance torque
 * tau_d = (D - diag(Dhat)) qdd + h (eq 4).  q, qd, qdd, tau, tau_d hold n
 * rows of 3; tau or tau_d may be NULL.  One call, vectorisable loop.
 * Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS, JDT_E_ARGUMENT (a non-finite
 * input; the message names the row and column). */
JDT_EXPORT int jdt_dynamics(const jdt_robot *r, size_t n, const double *q,
                            const double *qd, const double *qdd, double *tau,
                            double *tau_d, jdt_error *err);

/* Tip position. Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS, JDT_E_ARGUMENT. */
JDT_EXPORT int jdt_fk(const jdt_robot *r, const double q[3], double tip[2],
                      jdt_error *err);

/* Tip Jacobian J (2x3 row-major) and Jdot*qd (2).  Either output may be NULL.
 * Errors: as jdt_fk(). */
JDT_EXPORT int jdt_jacobian(const jdt_robot *r, const double q[3],
                            const double qd[3], double J[6], double Jdot_qd[2],
                            jdt_error *err);

/* Closed-form IK for (theta1, theta2) given theta3 and the tip.  Links 2-3
 * with theta3 fixed act as one virtual link of length rho and angle beta
 * (l2 + l3 e^{i theta3} = rho e^{i beta}); psi = theta2 + beta is the
 * virtual elbow, and `elbow` (+1/-1) picks the sign of sin(psi).
 * q receives (theta1, theta2, theta3), theta1 and theta2 in (-pi, pi].
 * Errors: JDT_E_NULL, JDT_E_LENGTH, JDT_E_MASS, JDT_E_ELBOW, JDT_E_ARGUMENT,
 * JDT_E_INFEASIBLE (tip out of reach for this theta3). */
JDT_EXPORT int jdt_ik(const jdt_robot *r, const double tip[2], double theta3,
                      int elbow, double q[3], jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Task: straight line and theta3-free redundancy resolution                 */
/* ------------------------------------------------------------------------ */

/* Tip position, velocity and acceleration at time t (clamped to
 * [0, duration]).  Any output may be NULL.
 * Errors: JDT_E_NULL, JDT_E_DURATION, JDT_E_PROFILE, JDT_E_POINT,
 * JDT_E_ARGUMENT (t not finite). */
JDT_EXPORT int jdt_path_eval(const jdt_path *path, double t, double x[2],
                             double xd[2], double xdd[2], jdt_error *err);

/* Everything the DP needs at one (t, theta3, dtheta3).  With the free
 * acceleration alpha = ddtheta3:
 *   ddtheta = ddtheta0 + ddtheta1 * alpha      (ddtheta1[2] == 1)
 *   tau     = tau0 + tau1 * alpha,  tau_d = tau_d0 + tau_d1 * alpha
 *   a0 = tau0[2], a1 = tau1[2]: tau3 = a0 + a1 alpha.                      */
typedef struct jdt_resolved {
    double theta[3];
    double dtheta[3];
    double ddtheta0[3], ddtheta1[3];
    double tau0[3], tau1[3];
    double tau_d0[3], tau_d1[3];
    double a0, a1;
    double sin_psi; /* virtual elbow, signed */
    double tip[2];  /* FK of theta (equals the path point) */
} jdt_resolved;

/* Resolve the dependent joints at (t, theta3, dtheta3) on the problem's path
 * and robot with its elbow branch.
 * Errors: JDT_E_NULL, any jdt_problem_validate() error of the robot, path,
 * elbow or thresholds, JDT_E_ARGUMENT (non-finite t/theta3/dtheta3),
 * JDT_E_INFEASIBLE (no IK, |sin psi| < sing_min, or |a1| < a1_min; *out is
 * still filled as far as it could be computed). */
JDT_EXPORT int jdt_resolve(const jdt_problem *p, double t, double theta3,
                           double dtheta3, jdt_resolved *out, jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Solver                                                                    */
/* ------------------------------------------------------------------------ */

/* Progress callback: called after each stage, on the thread that called
 * jdt_solve() and outside any parallel region, with the number of stages
 * done; return non-zero to cancel the solve (JDT_E_CANCELLED, no file). */
typedef int (*jdt_progress_fn)(void *userdata, int32_t stages_done,
                               int32_t stages_total);

typedef enum jdt_solve_method {
    JDT_SOLVE_FAST = 0,     /* exact pruning of the controls (default) */
    JDT_SOLVE_REFERENCE = 1 /* every control of every node: the reference */
} jdt_solve_method;

typedef struct jdt_solve_options {
    int threads;              /* 0: the OpenMP default; 1 without OpenMP */
    jdt_progress_fn progress; /* may be NULL */
    void *userdata;
    int method;               /* jdt_solve_method; both give the same bytes */
    /* Checkpoints: every checkpoint_s seconds of solving (0: after every
     * stage; < 0: never) the finished stages and the cost-to-go of the
     * last one are made durable in ".NAME.ckpt" beside the output. */
    double checkpoint_s;
    /* resume = 1: continue from the newest valid checkpoint of the same
     * problem, if there is one (else start afresh), and keep the partial
     * file and checkpoint when cancelled, so that it can be resumed again.
     * The result is byte-identical to an uninterrupted solve. */
    int resume;
    int *resumed_from;        /* if not NULL, receives the stage resumed
                                 from, or -1 for a fresh solve */
} jdt_solve_options;

/* Defaults: threads 0, no callback, JDT_SOLVE_FAST, checkpoint_s 60,
 * resume 0, resumed_from NULL. */
JDT_EXPORT void jdt_solve_options_init(jdt_solve_options *o);

/* Solve *p by backward DP and write the policy file `path`: written to
 * ".NAME.partial" beside it (locked: one solve a target at a time), its
 * whole size reserved first, synced and renamed into place, so `path` holds
 * the old file or a complete policy, never a partial one.
 * Parameters: p, the problem; path, the output file; opt, options (NULL for
 * the defaults); cost0, if not NULL, receives the DP cost-to-go at the
 * problem's start state (only on success); err, optional error report.
 * Memory: two stages of cost-to-go (16 bytes a node), a block table and a
 * slab, whatever the number of stages; above 32 MiB they live in an
 * unlinked file beside the output, mapped, not in anonymous memory.
 * Errors: all of jdt_problem_validate(), JDT_E_THREADS, JDT_E_ARGUMENT
 * (unknown method, non-finite checkpoint_s), JDT_E_BUSY (another solve
 * holds `path`'s partial file), JDT_E_CREATE,
 * JDT_E_NOSPACE, JDT_E_IO, JDT_E_NOMEM, JDT_E_CANCELLED, JDT_E_NO_SOLUTION
 * (the start state has infinite cost-to-go; no file is written). */
JDT_EXPORT int jdt_solve(const jdt_problem *p, const char *path,
                         const jdt_solve_options *opt, double *cost0,
                         jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Policy file                                                               */
/* ------------------------------------------------------------------------ */

typedef struct jdt_policy jdt_policy;

/* Open and validate a policy file; its control tensor is memory-mapped.
 * Errors: JDT_E_NULL, JDT_E_NOMEM, JDT_E_OPEN, JDT_E_IO, JDT_E_NOT_POLICY,
 * JDT_E_VERSION, JDT_E_ENDIAN, JDT_E_HEADER_CRC, JDT_E_FILE_SIZE,
 * JDT_E_HEADER_FIELD, JDT_E_INCOMPLETE. */
JDT_EXPORT int jdt_policy_open(const char *path, jdt_policy **out,
                               jdt_error *err);

/* Unmap and free.  NULL is a no-op. */
JDT_EXPORT void jdt_policy_close(jdt_policy *pol);

/* Check every stage slab's checksum (and that the file still has its
 * size).  Errors: JDT_E_NULL, JDT_E_FILE_SIZE (truncated while open),
 * JDT_E_IO, JDT_E_SLAB_CRC. */
JDT_EXPORT int jdt_policy_verify(const jdt_policy *pol, jdt_error *err);

/* The problem the policy solves. Errors: JDT_E_NULL. */
JDT_EXPORT int jdt_policy_problem(const jdt_policy *pol, jdt_problem *out,
                                  jdt_error *err);

/* The mapped control tensor: int16 indices into the tau3 axis, -1 where no
 * admissible control exists, laid out [stage][theta3][dtheta3].  Valid until
 * jdt_policy_close().  Errors: JDT_E_NULL. */
JDT_EXPORT int jdt_policy_controls(const jdt_policy *pol,
                                   const int16_t **data, int32_t dims[3],
                                   jdt_error *err);

/* The DP's cost-to-go at stage 0, read at (theta3, dtheta3) with the
 * policy's lookup mode (+inf if infeasible).
 * Errors: JDT_E_NULL, JDT_E_FILE_SIZE (truncated while open), JDT_E_IO,
 * JDT_E_ARGUMENT, JDT_E_START_OUTSIDE. */
JDT_EXPORT int jdt_policy_cost0(const jdt_policy *pol, double theta3,
                                double dtheta3, double *cost, jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Back-trace                                                                */
/* ------------------------------------------------------------------------ */

/* One stage of a traced motion; the field order is the CSV column order.
 * Accelerations and torques are those applied from t on. */
typedef struct jdt_trace_row {
    double t;
    double theta[3];
    double dtheta[3];
    double ddtheta[3];
    double tau[3];
    double tau_d[3];
    double P1, P2;
    double tip[2];
} jdt_trace_row;

typedef struct jdt_trace_summary {
    double dp_cost;     /* DP cost-to-go at the start */
    double traced_cost; /* sum over k < N-1 of dt * P(criterion) */
    double int_P1;      /* sum over k < N-1 of dt * P1 */
    double int_P2;
    double peak_P1, peak_P2;
    double max_abs_dtheta[3];
} jdt_trace_summary;

/* Follow the policy from (theta3, dtheta3) at t = 0 through every stage,
 * propagating the continuous state with the solver's integrator
 * (constant ddtheta3 over a stage).  Nearest-mode policies apply the
 * control of the nearest node; bilinear-mode policies interpolate tau3
 * bilinearly between the four surrounding nodes (the nearest node's control
 * where a neighbour has none).  At the last transition (stage N-2), whose
 * cost-to-go is known in closed form, the control is the exact Bellman
 * minimum at the continuous state, so the motion ends in the terminal set
 * |dtheta3| <= terminal_tol (the stored control is the fallback when no
 * control reaches it).  rows must hold `stages` rows; summary may be NULL.
 * Peaks and maxima in the summary cover all rows; the integrals cover the
 * N-1 stage intervals.
 * Errors: JDT_E_NULL, JDT_E_FILE_SIZE (truncated while open), JDT_E_IO,
 * JDT_E_ARGUMENT, JDT_E_START_OUTSIDE,
 * JDT_E_START_INFEASIBLE, JDT_E_NO_SOLUTION (the start's cost-to-go is
 * +inf), JDT_E_INFEASIBLE (the motion reached a state where the policy has
 * no valid control, left the grid, or ended outside the terminal set; the
 * message names the stage and the state). */
JDT_EXPORT int jdt_trace(const jdt_policy *pol, double theta3, double dtheta3,
                         jdt_trace_row *rows, size_t nrows,
                         jdt_trace_summary *summary, jdt_error *err);

/* ------------------------------------------------------------------------ */
/* Real-time query                                                          */
/* ------------------------------------------------------------------------ */

/* The policy's command at one instant, for a controller. */
typedef struct jdt_command {
    int32_t stage;     /* the stage read: floor(t / dt), in [0, N-1] */
    double tau3;       /* optimal joint-3 torque (N m): the policy's lookup
                          mode (nearest node, or the controls of the four
                          bracketing nodes interpolated); at stage N-2 the
                          exact minimum into the terminal set, as jdt_trace */
    double theta[3];   /* reference joint angles at (t, theta3) */
    double dtheta[3];  /* reference joint rates at (t, theta3, dtheta3) */
    double ddtheta[3]; /* reference joint accelerations under tau3 */
    double tau[3];     /* model torques of that motion (tau[2] = tau3) */
    double tau_d[3];   /* their disturbance part (what independent-joint
                          loops with constant inertia cannot see) */
} jdt_command;

/* The optimal tau3 at time t from the measured (theta3, dtheta3), with the
 * dependent joints' references and feedforward torques from the model.
 * Real-time safe: no allocation, no lock, no system call; it reads four
 * int16 of the mapping at most, solves one closed-form IK and evaluates the
 * affine dynamics: constant time, except at stage N-2, where it scans the
 * controls into the terminal set (n_tau3 IKs).  Unlike jdt_trace it does
 * not re-check the file's size (a system call): lock the file against
 * truncation, or call jdt_policy_verify() at start-up.
 * Errors: JDT_E_NULL; JDT_E_ARGUMENT (t, theta3 or dtheta3 not finite, or t
 * outside [0, duration]); JDT_E_START_OUTSIDE (the state is outside the
 * grid); JDT_E_INFEASIBLE (no IK, near-singular, |a1| < a1_min, or no
 * admissible control at that state). */
JDT_EXPORT int jdt_policy_query(const jdt_policy *pol, double t,
                                double theta3, double dtheta3,
                                jdt_command *out, jdt_error *err);

/* Number of rows jdt_trace() writes (the number of stages); 0 if pol NULL. */
JDT_EXPORT size_t jdt_policy_stages(const jdt_policy *pol);

#ifdef __cplusplus
}
#endif

#endif /* JDT_H */
