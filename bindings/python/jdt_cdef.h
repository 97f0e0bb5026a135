/* jdt_cdef.h - the cffi declarations of include/jdt.h (API mode: cffi's
 * compiler checks every struct layout and constant against the header).
 * Kept by hand; tests/test_api.py checks that every status is here. */

#define JDT_OK ...
#define JDT_E_NULL ...
#define JDT_E_NOMEM ...
#define JDT_E_LENGTH ...
#define JDT_E_MASS ...
#define JDT_E_DURATION ...
#define JDT_E_PROFILE ...
#define JDT_E_POINT ...
#define JDT_E_BOUNDS ...
#define JDT_E_GRID_SIZE ...
#define JDT_E_GRID_OVERFLOW ...
#define JDT_E_CONTROL_COUNT ...
#define JDT_E_CRITERION ...
#define JDT_E_INTERP ...
#define JDT_E_THRESHOLD ...
#define JDT_E_ELBOW ...
#define JDT_E_START_OUTSIDE ...
#define JDT_E_START_INFEASIBLE ...
#define JDT_E_UNREACHABLE ...
#define JDT_E_NO_SOLUTION ...
#define JDT_E_INFEASIBLE ...
#define JDT_E_STAGE ...
#define JDT_E_CANCELLED ...
#define JDT_E_CREATE ...
#define JDT_E_NOSPACE ...
#define JDT_E_IO ...
#define JDT_E_OPEN ...
#define JDT_E_NOT_POLICY ...
#define JDT_E_VERSION ...
#define JDT_E_ENDIAN ...
#define JDT_E_HEADER_CRC ...
#define JDT_E_FILE_SIZE ...
#define JDT_E_HEADER_FIELD ...
#define JDT_E_INCOMPLETE ...
#define JDT_E_SLAB_CRC ...
#define JDT_E_ARGUMENT ...
#define JDT_E_THREADS ...
#define JDT_E_BUSY ...

typedef struct jdt_error {
    int code;
    char message[320];
} jdt_error;

const char *jdt_strerror(int code);
const char *jdt_status_name(int code);
const char *jdt_version(void);

typedef struct jdt_robot {
    double length[3];
    double mass[3];
} jdt_robot;

#define JDT_PROFILE_QUINTIC ...
#define JDT_PROFILE_CUBIC ...
#define JDT_CRITERION_P1 ...
#define JDT_CRITERION_P2 ...
#define JDT_INTERP_NEAREST ...
#define JDT_INTERP_BILINEAR ...

typedef struct jdt_path {
    double start[2];
    double end[2];
    double duration;
    int profile;
} jdt_path;

typedef struct jdt_axis {
    double min;
    double max;
    int32_t n;
} jdt_axis;

typedef struct jdt_grid {
    jdt_axis theta3;
    jdt_axis dtheta3;
    jdt_axis tau3;
    int32_t stages;
} jdt_grid;

typedef struct jdt_problem {
    jdt_robot robot;
    jdt_path path;
    jdt_grid grid;
    int criterion;
    int interp;
    int elbow;
    double start_theta3;
    double start_dtheta3;
    double sing_min;
    double a1_min;
    double terminal_tol;
} jdt_problem;

int jdt_problem_preset(jdt_problem *p, const char *name, jdt_error *err);
int jdt_problem_validate(const jdt_problem *p, jdt_error *err);
int jdt_robot_validate(const jdt_robot *r, jdt_error *err);
int jdt_inertia(const jdt_robot *r, const double q[3], double D[9],
                jdt_error *err);
int jdt_constant_inertia(const jdt_robot *r, double Dhat[3], jdt_error *err);
int jdt_dynamics(const jdt_robot *r, size_t n, const double *q,
                 const double *qd, const double *qdd, double *tau,
                 double *tau_d, jdt_error *err);
int jdt_fk(const jdt_robot *r, const double q[3], double tip[2],
           jdt_error *err);
int jdt_path_eval(const jdt_path *path, double t, double x[2], double xd[2],
                  double xdd[2], jdt_error *err);

typedef int (*jdt_progress_fn)(void *userdata, int32_t stages_done,
                               int32_t stages_total);

#define JDT_SOLVE_FAST ...
#define JDT_SOLVE_REFERENCE ...

typedef struct jdt_solve_options {
    int threads;
    jdt_progress_fn progress;
    void *userdata;
    int method;
    double checkpoint_s;
    int resume;
    int *resumed_from;
} jdt_solve_options;

void jdt_solve_options_init(jdt_solve_options *o);
int jdt_solve(const jdt_problem *p, const char *path,
              const jdt_solve_options *opt, double *cost0, jdt_error *err);

typedef struct jdt_policy jdt_policy;
int jdt_policy_open(const char *path, jdt_policy **out, jdt_error *err);
void jdt_policy_close(jdt_policy *pol);
int jdt_policy_verify(const jdt_policy *pol, jdt_error *err);
int jdt_policy_problem(const jdt_policy *pol, jdt_problem *out,
                       jdt_error *err);
int jdt_policy_controls(const jdt_policy *pol, const int16_t **data,
                        int32_t dims[3], jdt_error *err);
int jdt_policy_cost0(const jdt_policy *pol, double theta3, double dtheta3,
                     double *cost, jdt_error *err);
size_t jdt_policy_stages(const jdt_policy *pol);
typedef struct jdt_command {
    int32_t stage;
    double tau3;
    double theta[3];
    double dtheta[3];
    double ddtheta[3];
    double tau[3];
    double tau_d[3];
} jdt_command;
int jdt_policy_query(const jdt_policy *pol, double t, double theta3,
                     double dtheta3, jdt_command *out, jdt_error *err);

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
    double dp_cost;
    double traced_cost;
    double int_P1;
    double int_P2;
    double peak_P1, peak_P2;
    double max_abs_dtheta[3];
} jdt_trace_summary;

int jdt_trace(const jdt_policy *pol, double theta3, double dtheta3,
              jdt_trace_row *rows, size_t nrows, jdt_trace_summary *summary,
              jdt_error *err);

/* the Python side of the progress callback (jdt/_solve.py) */
extern "Python" int _jdt_py_progress(void *userdata, int32_t stages_done,
                                     int32_t stages_total);
