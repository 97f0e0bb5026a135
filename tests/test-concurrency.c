/*
 * test-concurrency.c - the C API has no global mutable state: one policy
 * is read at once by several threads (a shared handle and handles of
 * their own) and several processes, while another process solves a
 * different problem into the same directory; every reader gets exactly the
 * rows a lone reader gets, every error goes to its own jdt_error.
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <check.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

static char tmpdir[256];
static char path_a[300], path_b[300];

#define ROUNDS 40
#define MAXROWS 64

typedef struct expect {
    const jdt_policy *shared;
    jdt_problem p;
    jdt_trace_row rows[3][MAXROWS];
    size_t n;
    double starts[3][2];
} expect;

static expect want;

/* Trace the three starts with pol and compare bit for bit; also provoke
 * an error per round and check it lands in this call's jdt_error. */
static int check_reader(const jdt_policy *pol)
{
    jdt_trace_row rows[MAXROWS];
    jdt_trace_summary sum;
    jdt_error e;
    int r, s;
    for (r = 0; r < ROUNDS; r++) {
        for (s = 0; s < 3; s++) {
            if (jdt_trace(pol, want.starts[s][0], want.starts[s][1], rows,
                          want.n, &sum, &e) != JDT_OK)
                return 1;
            if (memcmp(rows, want.rows[s], want.n * sizeof rows[0]) != 0)
                return 2;
        }
        /* a start outside the grid: this thread's error, this message */
        {
            char num[32];
            snprintf(num, sizeof num, "(%.17g,", 100.0 + r);
            if (jdt_trace(pol, 100.0 + r, 0.0, rows, want.n, &sum, &e) !=
                    JDT_E_START_OUTSIDE ||
                e.code != JDT_E_START_OUTSIDE || !strstr(e.message, num))
                return 3;
        }
        if (r % 10 == 0 && jdt_policy_verify(pol, &e) != JDT_OK)
            return 4;
    }
    return 0;
}

static void *thread_main(void *arg)
{
    const int own = *(const int *)arg;
    jdt_policy *pol = NULL;
    long rc;
    if (own) {
        if (jdt_policy_open(path_a, &pol, NULL) != JDT_OK)
            return (void *)10L;
        rc = check_reader(pol);
        jdt_policy_close(pol);
    } else {
        rc = check_reader(want.shared);
    }
    return (void *)rc;
}

START_TEST(readers_and_a_writer)
{
    jdt_problem b;
    jdt_policy *pol;
    pthread_t th[6];
    int own[6], i, s, st;
    pid_t writer, readers[3];
    jdt_trace_summary sum;

    ck_assert_int_eq(jdt_problem_preset(&want.p, "paper", NULL), JDT_OK);
    want.p.grid.theta3.n = 741;
    want.p.grid.stages = 31;
    want.p.terminal_tol = 0.5;
    snprintf(path_a, sizeof path_a, "%s/a.jdtp", tmpdir);
    snprintf(path_b, sizeof path_b, "%s/b.jdtp", tmpdir);
    ck_assert_int_eq(jdt_solve(&want.p, path_a, NULL, NULL, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_open(path_a, &pol, NULL), JDT_OK);
    want.shared = pol;
    want.n = (size_t)want.p.grid.stages;
    for (s = 0; s < 3; s++) {
        want.starts[s][0] = want.p.start_theta3 + 0.01 * s;
        want.starts[s][1] = 0.0;
        ck_assert_int_eq(jdt_trace(pol, want.starts[s][0], want.starts[s][1],
                                   want.rows[s], want.n, &sum, NULL),
                         JDT_OK);
    }

    /* another problem solved into the same directory meanwhile */
    writer = fork();
    ck_assert_int_ge(writer, 0);
    if (writer == 0) {
        /* one thread: an OpenMP pool does not survive fork() */
        jdt_solve_options o;
        jdt_solve_options_init(&o);
        o.threads = 1;
        b = want.p;
        b.criterion = JDT_CRITERION_P2;
        b.grid.stages = 121;
        _exit(jdt_solve(&b, path_b, &o, NULL, NULL) == JDT_OK ? 0 : 1);
    }
    for (i = 0; i < 3; i++) { /* reader processes, handles of their own */
        readers[i] = fork();
        ck_assert_int_ge(readers[i], 0);
        if (readers[i] == 0) {
            jdt_policy *mine;
            if (jdt_policy_open(path_a, &mine, NULL) != JDT_OK)
                _exit(10);
            st = check_reader(mine);
            jdt_policy_close(mine);
            _exit(st);
        }
    }
    for (i = 0; i < 6; i++) { /* threads: three share a handle */
        own[i] = i % 2;
        ck_assert_int_eq(pthread_create(&th[i], NULL, thread_main, &own[i]), 0);
    }
    for (i = 0; i < 6; i++) {
        void *ret;
        ck_assert_int_eq(pthread_join(th[i], &ret), 0);
        ck_assert_msg(ret == NULL, "thread %d failed: %ld", i, (long)ret);
    }
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(waitpid(readers[i], &st, 0), readers[i]);
        ck_assert_msg(WIFEXITED(st) && WEXITSTATUS(st) == 0,
                      "reader process %d failed: %d", i,
                      WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    }
    ck_assert_int_eq(waitpid(writer, &st, 0), writer);
    ck_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    jdt_policy_close(pol);
    ck_assert_int_eq(jdt_policy_open(path_b, &pol, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_verify(pol, NULL), JDT_OK);
    jdt_policy_close(pol);
    /* A is untouched by all of it */
    ck_assert_int_eq(jdt_policy_open(path_a, &pol, NULL), JDT_OK);
    ck_assert_int_eq(jdt_policy_verify(pol, NULL), JDT_OK);
    jdt_policy_close(pol);
    unlink(path_a);
    unlink(path_b);
}
END_TEST

/* Solves on several threads at once, into different files, each with its
 * own options and errors: the same bytes as one at a time. */
static void *solve_main(void *arg)
{
    const char *path = (const char *)arg;
    jdt_solve_options o;
    jdt_error e;
    jdt_solve_options_init(&o);
    o.threads = 1;
    return (void *)(long)jdt_solve(&want.p, path, &o, NULL, &e);
}

START_TEST(parallel_solves)
{
    char paths[3][300], ref[300];
    pthread_t th[3];
    int i;
    ck_assert_int_eq(jdt_problem_preset(&want.p, "paper", NULL), JDT_OK);
    want.p.grid.theta3.n = 741;
    want.p.grid.stages = 31;
    want.p.terminal_tol = 0.5;
    snprintf(ref, sizeof ref, "%s/ref.jdtp", tmpdir);
    ck_assert_int_eq(jdt_solve(&want.p, ref, NULL, NULL, NULL), JDT_OK);
    for (i = 0; i < 3; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/p%d.jdtp", tmpdir, i);
        ck_assert_int_eq(pthread_create(&th[i], NULL, solve_main, paths[i]), 0);
    }
    for (i = 0; i < 3; i++) {
        void *ret;
        FILE *fa, *fb;
        int ca, cb, same = 1;
        ck_assert_int_eq(pthread_join(th[i], &ret), 0);
        ck_assert_int_eq((long)ret, JDT_OK);
        fa = fopen(ref, "rb");
        fb = fopen(paths[i], "rb");
        ck_assert(fa && fb);
        do {
            ca = fgetc(fa);
            cb = fgetc(fb);
            same = same && ca == cb;
        } while (ca != EOF && cb != EOF);
        fclose(fa);
        fclose(fb);
        ck_assert_msg(same, "parallel solve %d differs", i);
        unlink(paths[i]);
    }
    unlink(ref);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("concurrency");
    TCase *tc = tcase_create("concurrency");
    int rc;
    test_tmpdir(tmpdir, sizeof tmpdir, "concurrency");
    tcase_add_test(tc, readers_and_a_writer);
    tcase_add_test(tc, parallel_solves);
    suite_add_tcase(s, tc);
    rc = test_run(s);
    rmdir(tmpdir);
    return rc;
}
