/* jdt-trace - follow a policy file from an initial state and print the
 * motion as CSV (default) or JSON, or a one-object JSON summary. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <signal.h>
#include <unistd.h>

static const char usage[] =
    "Usage: jdt-trace [OPTION]... FILE\n"
    "Trace the optimal motion stored in policy FILE.\n"
    "\n"
    "      --theta3 X        initial theta3 (rad; default: the problem's start)\n"
    "      --dtheta3 X       initial dtheta3 (rad/s; default: the problem's)\n"
    "      --format csv|json rows as CSV (default) or a JSON array of objects\n"
    "      --summary         print one JSON object of figures instead of rows\n"
    "      --verify          check every stage checksum first\n"
    "  -h, --help            this text\n"
    "\n"
    "CSV columns (SI units, radians; row k's accelerations and torques are\n"
    "those applied from t_k on):\n"
    "  t,theta1,theta2,theta3,dtheta1,dtheta2,dtheta3,ddtheta1,ddtheta2,\n"
    "  ddtheta3,tau1,tau2,tau3,tau_d1,tau_d2,tau_d3,P1,P2,x,y\n"
    "Exit status: 0 success, 1 error, 2 usage error.\n";

static const char *const columns[20] = {
    "t",       "theta1",  "theta2",  "theta3",   "dtheta1", "dtheta2", "dtheta3",
    "ddtheta1", "ddtheta2", "ddtheta3", "tau1",   "tau2",    "tau3",    "tau_d1",
    "tau_d2",  "tau_d3",  "P1",      "P2",       "x",       "y"};

static void row_values(const jdt_trace_row *r, double v[20])
{
    int q;
    v[0] = r->t;
    for (q = 0; q < 3; q++) {
        v[1 + q] = r->theta[q];
        v[4 + q] = r->dtheta[q];
        v[7 + q] = r->ddtheta[q];
        v[10 + q] = r->tau[q];
        v[13 + q] = r->tau_d[q];
    }
    v[16] = r->P1;
    v[17] = r->P2;
    v[18] = r->tip[0];
    v[19] = r->tip[1];
}

static void print_axis(const char *name, const jdt_axis *a)
{
    printf("\"%s\": {\"min\": ", name);
    cli_json_number(stdout, a->min);
    printf(", \"max\": ");
    cli_json_number(stdout, a->max);
    printf(", \"n\": %ld}", (long)a->n);
}

static void print_summary(const jdt_problem *p, double th, double w,
                          const jdt_trace_summary *s)
{
    static const char *const crit[2] = {"P1", "P2"};
    static const char *const interp[2] = {"nearest", "bilinear"};
    static const char *const prof[2] = {"quintic", "cubic"};
    int q;
    printf("{\"criterion\": \"%s\", \"interp\": \"%s\", \"profile\": \"%s\", ",
           crit[p->criterion], interp[p->interp], prof[p->path.profile]);
    printf("\"grid\": {");
    print_axis("theta3", &p->grid.theta3);
    printf(", ");
    print_axis("dtheta3", &p->grid.dtheta3);
    printf(", ");
    print_axis("tau3", &p->grid.tau3);
    printf(", \"stages\": %ld}, \"start\": [", (long)p->grid.stages);
    cli_json_number(stdout, th);
    printf(", ");
    cli_json_number(stdout, w);
    printf("], \"dp_cost\": ");
    cli_json_number(stdout, s->dp_cost);
    printf(", \"traced_cost\": ");
    cli_json_number(stdout, s->traced_cost);
    printf(", \"int_P1\": ");
    cli_json_number(stdout, s->int_P1);
    printf(", \"int_P2\": ");
    cli_json_number(stdout, s->int_P2);
    printf(", \"peak_P1\": ");
    cli_json_number(stdout, s->peak_P1);
    printf(", \"peak_P2\": ");
    cli_json_number(stdout, s->peak_P2);
    printf(", \"max_abs_dtheta\": [");
    for (q = 0; q < 3; q++) {
        cli_json_number(stdout, s->max_abs_dtheta[q]);
        printf(q < 2 ? ", " : "]}\n");
    }
}

/* The library checks the file's size before it reads the mapping; a
 * truncation racing a read can still raise SIGBUS: report it as an error
 * (exit 1), not a crash.  Only async-signal-safe calls here. */
static void on_sigbus(int sig)
{
    static const char msg[] =
        "jdt-trace: error: the policy file was truncated while being read "
        "(SIGBUS); no output is complete\n";
    (void)sig;
    if (write(STDERR_FILENO, msg, sizeof msg - 1) < 0) {
        /* nothing more can be done */
    }
    _exit(1);
}

int main(int argc, char **argv)
{
    {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_sigbus;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGBUS, &sa, NULL);
    }
    const char *file = NULL, *format = "csv";
    int summary = 0, verify = 0, have_th = 0, have_w = 0, i, rc;
    double th = 0.0, w = 0.0;
    jdt_policy *pol = NULL;
    jdt_problem p;
    jdt_trace_row *rows;
    jdt_trace_summary s;
    jdt_error e;
    size_t n, k;

    cli_prog = "jdt-trace";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage, stdout);
            return 0;
        } else if (!strcmp(a, "--theta3")) {
            th = cli_double(a, cli_value(argc, argv, &i));
            have_th = 1;
        } else if (!strcmp(a, "--dtheta3")) {
            w = cli_double(a, cli_value(argc, argv, &i));
            have_w = 1;
        } else if (!strcmp(a, "--format")) {
            format = cli_value(argc, argv, &i);
            if (strcmp(format, "csv") && strcmp(format, "json"))
                cli_usage_error("--format = \"%s\": must be csv or json%s",
                                format, "");
        } else if (!strcmp(a, "--summary")) {
            summary = 1;
        } else if (!strcmp(a, "--verify")) {
            verify = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            cli_usage_error("unknown option \"%s\"%s", a, "");
        } else if (file) {
            cli_usage_error("more than one FILE (\"%s\")%s", a, "");
        } else {
            file = a;
        }
    }
    if (!file)
        cli_usage_error("missing policy FILE%s%s", "", "");
#ifdef JDT_CLI_PARSE_ONLY
    return 0; /* the fuzz harness: parsing only */
#endif
    if ((rc = jdt_policy_open(file, &pol, &e)))
        return cli_fail(rc, &e);
    if (verify && (rc = jdt_policy_verify(pol, &e))) {
        jdt_policy_close(pol);
        return cli_fail(rc, &e);
    }
    jdt_policy_problem(pol, &p, NULL);
    if (!have_th)
        th = p.start_theta3;
    if (!have_w)
        w = p.start_dtheta3;
    n = jdt_policy_stages(pol);
    rows = malloc(n * sizeof *rows);
    if (!rows) {
        jdt_policy_close(pol);
        fprintf(stderr, "%s: error: out of memory\n", cli_prog);
        return 1;
    }
    rc = jdt_trace(pol, th, w, rows, n, &s, &e);
    jdt_policy_close(pol);
    if (rc) {
        free(rows);
        return cli_fail(rc, &e);
    }
    if (summary) {
        print_summary(&p, th, w, &s);
    } else if (!strcmp(format, "csv")) {
        for (i = 0; i < 20; i++)
            printf(i ? ",%s" : "%s", columns[i]);
        putchar('\n');
        for (k = 0; k < n; k++) {
            double v[20];
            row_values(rows + k, v);
            for (i = 0; i < 20; i++)
                printf(i ? ",%.17g" : "%.17g", v[i]);
            putchar('\n');
        }
    } else {
        printf("[\n");
        for (k = 0; k < n; k++) {
            double v[20];
            row_values(rows + k, v);
            printf("  {");
            for (i = 0; i < 20; i++) {
                printf(i ? ", \"%s\": " : "\"%s\": ", columns[i]);
                cli_json_number(stdout, v[i]);
            }
            printf(k + 1 < n ? "},\n" : "}\n");
        }
        printf("]\n");
    }
    free(rows);
    if (fflush(stdout) || ferror(stdout)) {
        fprintf(stderr, "%s: error: cannot write the output\n", cli_prog);
        return 1;
    }
    return 0;
}
