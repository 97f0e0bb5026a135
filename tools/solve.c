/* jdt-solve - solve a JDT-minimising DP problem and write its policy file. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <signal.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* SIGINT/SIGTERM cancel the solve at the next stage: the library then
 * removes its temporary file, and nothing is left at the output path. */
static volatile sig_atomic_t interrupted = 0;

static void on_signal(int sig) { interrupted = sig; }

static const char usage[] =
    "Usage: jdt-solve [OPTION]... -o FILE\n"
    "Solve the minimum joint-disturbance-torque DP and write a policy file.\n"
    "\n"
    "  -o, --output FILE       policy file to write (required)\n"
    "      --preset NAME       start from a preset (default: paper)\n"
    "      --criterion P1|P2   |tau_d|^2 (default) or |tau|^2\n"
    "      --interp nearest|bilinear   next-stage cost lookup (default bilinear)\n"
    "      --profile quintic|cubic     tip time profile (default quintic)\n"
    "      --theta3-min X, --theta3-max X, --theta3-n N      theta3 axis (rad)\n"
    "      --dtheta3-min X, --dtheta3-max X, --dtheta3-n N   dtheta3 axis (rad/s)\n"
    "      --tau3-min X, --tau3-max X, --tau3-n N            controls (N m)\n"
    "      --stages N          time stages over the motion\n"
    "      --duration T        motion time (s)\n"
    "      --lengths L1,L2,L3  link lengths (m)\n"
    "      --masses M1,M2,M3   link masses (kg)\n"
    "      --start X,Y         tip start (m); --start-pose Q1,Q2,Q3 sets it by FK\n"
    "                          and the initial theta3 (deg)\n"
    "      --end X,Y           tip end (m)\n"
    "      --start-theta3 X, --start-dtheta3 X   initial state of the trace\n"
    "      --elbow 1|-1        IK branch (sign of sin psi)\n"
    "      --sing-min X        feasibility: |sin psi| >= X\n"
    "      --a1-min X          feasibility: |a1| >= X (kg m^2)\n"
    "      --terminal-tol X    |dtheta3(T)| <= X (0: half a dtheta3 cell)\n"
    "      --threads N         worker threads (0: all)\n"
    "      --checkpoint S      make progress durable every S seconds (default\n"
    "                          60; 0: every stage; < 0: never)\n"
    "      --resume            continue an interrupted solve of the same\n"
    "                          problem from its checkpoint (byte-identical\n"
    "                          result); keep the checkpoint on SIGINT/SIGTERM\n"
    "      --method fast|reference  exact pruning (default) or every control;\n"
    "                          both write the same bytes\n"
    "  -q, --quiet             no progress line\n"
    "  -h, --help              this text\n"
    "\n"
    "On success prints one JSON line: policy, cost0, seconds, bytes,\n"
    "resumed_from (the stage a --resume continued from, or -1).\n"
    "Exit status: 0 success, 1 solve error, 2 usage error.\n";

typedef struct progress {
    int on;
    double t0;
    long nodes;
} progress;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int on_progress(void *ud, int32_t done, int32_t total)
{
    progress *p = (progress *)ud;
    if (interrupted)
        return 1;
    if (p->on) {
        const double el = now() - p->t0;
        const double rate = el > 0 ? (double)done * (double)p->nodes / el : 0;
        const double eta = done > 0 ? el * (double)(total - done) / done : 0;
        fprintf(stderr, "\rstage %ld/%ld  %.3g nodes/s  ETA %.0f s   ",
                (long)done, (long)total, rate, eta);
        if (done == total)
            fputc('\n', stderr);
    }
    return 0;
}

static int choice(const char *flag, const char *v, const char *a,
                  const char *b)
{
    if (strcmp(v, a) == 0)
        return 0;
    if (strcmp(v, b) == 0)
        return 1;
    fprintf(stderr, "%s: %s = \"%s\": must be %s or %s\nTry '%s --help'.\n",
            cli_prog, flag, v, a, b, cli_prog);
    CLI_EXIT(2);
}

int main(int argc, char **argv)
{
    jdt_problem p;
    jdt_solve_options o;
    jdt_error e;
    progress pr;
    const char *out = NULL, *preset = "paper";
    double cost0, t0, pose[3];
    int resumed = -1;
    int i, rc, quiet = 0, have_pose = 0;

    cli_prog = "jdt-solve";
    /* the preset first, so that other flags override it in any order */
    for (i = 1; i < argc; i++)
        if (strcmp(argv[i], "--preset") == 0 && i + 1 < argc)
            preset = argv[i + 1];
    if ((rc = jdt_problem_preset(&p, preset, &e)))
        cli_usage_error("--preset: %s%s", e.message, "");
    jdt_solve_options_init(&o);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return 0;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            out = cli_value(argc, argv, &i);
        } else if (!strcmp(a, "--preset")) {
            (void)cli_value(argc, argv, &i);
        } else if (!strcmp(a, "--criterion")) {
            p.criterion = choice(a, cli_value(argc, argv, &i), "P1", "P2");
        } else if (!strcmp(a, "--interp")) {
            p.interp = choice(a, cli_value(argc, argv, &i), "nearest",
                              "bilinear") ? JDT_INTERP_BILINEAR
                                          : JDT_INTERP_NEAREST;
        } else if (!strcmp(a, "--profile")) {
            p.path.profile = choice(a, cli_value(argc, argv, &i), "quintic",
                                    "cubic") ? JDT_PROFILE_CUBIC
                                             : JDT_PROFILE_QUINTIC;
        } else if (!strcmp(a, "--theta3-min")) {
            p.grid.theta3.min = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--theta3-max")) {
            p.grid.theta3.max = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--theta3-n")) {
            p.grid.theta3.n = (int32_t)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--dtheta3-min")) {
            p.grid.dtheta3.min = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--dtheta3-max")) {
            p.grid.dtheta3.max = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--dtheta3-n")) {
            p.grid.dtheta3.n = (int32_t)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--tau3-min")) {
            p.grid.tau3.min = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--tau3-max")) {
            p.grid.tau3.max = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--tau3-n")) {
            p.grid.tau3.n = (int32_t)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--stages")) {
            p.grid.stages = (int32_t)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--duration")) {
            p.path.duration = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--lengths")) {
            cli_vec(a, cli_value(argc, argv, &i), p.robot.length, 3);
        } else if (!strcmp(a, "--masses")) {
            cli_vec(a, cli_value(argc, argv, &i), p.robot.mass, 3);
        } else if (!strcmp(a, "--start")) {
            cli_vec(a, cli_value(argc, argv, &i), p.path.start, 2);
        } else if (!strcmp(a, "--start-pose")) {
            /* applied after every flag, with the final link lengths */
            cli_vec(a, cli_value(argc, argv, &i), pose, 3);
            have_pose = 1;
        } else if (!strcmp(a, "--end")) {
            cli_vec(a, cli_value(argc, argv, &i), p.path.end, 2);
        } else if (!strcmp(a, "--start-theta3")) {
            p.start_theta3 = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--start-dtheta3")) {
            p.start_dtheta3 = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--elbow")) {
            p.elbow = (int)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--sing-min")) {
            p.sing_min = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--a1-min")) {
            p.a1_min = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--terminal-tol")) {
            p.terminal_tol = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--method")) {
            o.method = choice(a, cli_value(argc, argv, &i), "fast", "reference")
                           ? JDT_SOLVE_REFERENCE
                           : JDT_SOLVE_FAST;
        } else if (!strcmp(a, "--threads")) {
            o.threads = (int)cli_long(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--checkpoint")) {
            o.checkpoint_s = cli_double(a, cli_value(argc, argv, &i));
        } else if (!strcmp(a, "--resume")) {
            o.resume = 1;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            quiet = 1;
        } else {
            cli_usage_error("unknown option \"%s\"%s", a, "");
        }
    }
    if (!out)
        cli_usage_error("missing -o FILE%s%s", "", "");
    if (have_pose) {
        int q;
        for (q = 0; q < 3; q++)
            pose[q] *= 3.14159265358979323846 / 180.0;
        if ((rc = jdt_fk(&p.robot, pose, p.path.start, &e)))
            return cli_fail(rc, &e);
        p.start_theta3 = pose[2];
    }
#ifdef JDT_CLI_PARSE_ONLY
    /* the fuzz harness: parsing and validation only, no solve */
    (void)quiet;
    (void)t0;
    (void)cost0;
    (void)resumed;
    (void)pr;
    return jdt_problem_validate(&p, &e) ? 1 : 0;
#endif
    o.resumed_from = &resumed;
    pr.on = !quiet && isatty(STDERR_FILENO);
    pr.nodes = (long)p.grid.theta3.n * (long)p.grid.dtheta3.n;
    pr.t0 = t0 = now();
    o.progress = on_progress;
    o.userdata = &pr;
    {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
    }
    if ((rc = jdt_solve(&p, out, &o, &cost0, &e))) {
        if (pr.on)
            fputc('\n', stderr);
        if (rc == JDT_E_CANCELLED && interrupted) {
            if (o.resume)
                fprintf(stderr,
                        "%s: interrupted by signal %d; no file written; "
                        "checkpoint kept: run again with --resume\n",
                        cli_prog, (int)interrupted);
            else
                fprintf(stderr, "%s: interrupted by signal %d; no file written\n",
                        cli_prog, (int)interrupted);
            return 128 + (int)interrupted;
        }
        return cli_fail(rc, &e);
    }
    {
        const double el = now() - t0;
        struct stat st;
        printf("{\"policy\": ");
        cli_json_string(stdout, out);
        printf(", \"cost0\": ");
        cli_json_number(stdout, cost0);
        printf(", \"seconds\": %.3f, \"bytes\": %.0f, \"resumed_from\": %d}\n",
               el, stat(out, &st) ? -1.0 : (double)st.st_size, resumed);
    }
    if (fflush(stdout) || ferror(stdout)) {
        fprintf(stderr, "%s: error: cannot write to standard output\n",
                cli_prog);
        return 1;
    }
    return 0;
}
