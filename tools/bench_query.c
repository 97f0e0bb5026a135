/* jdt-bench-query - latency of jdt_policy_query, as a controller calls it.
 *
 *   jdt-bench-query POLICY [N]
 *
 * Traces the policy from its start, then makes N queries (default 1e6) at
 * random times inside random stages, from states near the traced ones
 * (uniform within +-2 cells), each timed with CLOCK_MONOTONIC.  Prints one
 * JSON object: median, 99th and 99.9th percentile and maximum in ns, the
 * clock's own cost (the same timing around nothing), and how many queries
 * returned an error (states that are infeasible or outside the grid).
 * Uses nothing but the public header, like an outside controller. */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static unsigned long long rng = 88172645463325252ull;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static double pct(const double *s, long n, double p)
{
    long i = (long)(p * (double)(n - 1) + 0.5);
    return s[i < 0 ? 0 : i >= n ? n - 1 : i];
}

int main(int argc, char **argv)
{
    jdt_policy *pol;
    jdt_problem p;
    jdt_trace_row *rows;
    jdt_error e;
    jdt_command c;
    double *lat, *clk, dt, hth, hw, sink = 0.0;
    long n = argc > 2 ? atol(argv[2]) : 1000000L, i, errors = 0;
    size_t N;
    if (argc < 2 || n < 1) {
        fprintf(stderr, "usage: jdt-bench-query POLICY [N]\n");
        return 2;
    }
    if (jdt_policy_open(argv[1], &pol, &e)) {
        fprintf(stderr, "jdt-bench-query: %s\n", e.message);
        return 1;
    }
    jdt_policy_problem(pol, &p, NULL);
    N = jdt_policy_stages(pol);
    rows = malloc(N * sizeof *rows);
    lat = malloc((size_t)n * sizeof *lat);
    clk = malloc((size_t)n * sizeof *clk);
    if (!rows || !lat || !clk)
        return 1;
    if (jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, N, NULL, &e)) {
        fprintf(stderr, "jdt-bench-query: %s\n", e.message);
        return 1;
    }
    dt = p.path.duration / (double)(N - 1);
    hth = (p.grid.theta3.max - p.grid.theta3.min) / (p.grid.theta3.n - 1);
    hw = (p.grid.dtheta3.max - p.grid.dtheta3.min) / (p.grid.dtheta3.n - 1);
    for (i = 0; i < n; i++) {
        const size_t k = (size_t)(urand() * (double)(N - 1));
        const double t = rows[k].t + urand() * dt * 0.999;
        const double th = rows[k].theta[2] + (2.0 * urand() - 1.0) * 2.0 * hth;
        const double w = rows[k].dtheta[2] + (2.0 * urand() - 1.0) * 2.0 * hw;
        double t0 = now_ns(), t1;
        const int rc = jdt_policy_query(pol, t, th, w, &c, &e);
        t1 = now_ns();
        lat[i] = t1 - t0;
        errors += rc != JDT_OK;
        sink += c.tau3;
        t0 = now_ns();
        t1 = now_ns();
        clk[i] = t1 - t0;
    }
    qsort(lat, (size_t)n, sizeof *lat, cmp);
    qsort(clk, (size_t)n, sizeof *clk, cmp);
    printf("{\"queries\": %ld, \"errors\": %ld, \"median_ns\": %.0f, "
           "\"p99_ns\": %.0f, \"p999_ns\": %.0f, \"max_ns\": %.0f, "
           "\"clock_median_ns\": %.0f, \"interp\": \"%s\", \"sink\": %.3g}\n",
           n, errors, pct(lat, n, 0.5), pct(lat, n, 0.99), pct(lat, n, 0.999),
           lat[n - 1], pct(clk, n, 0.5),
           p.interp == JDT_INTERP_NEAREST ? "nearest" : "bilinear", sink);
    free(rows);
    free(lat);
    free(clk);
    jdt_policy_close(pol);
    return 0;
}
