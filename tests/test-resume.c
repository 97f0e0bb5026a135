/*
 * test-resume.c - checkpoints and resume: a solve killed with SIGKILL at
 * random moments and resumed each time ends byte-identical to an
 * uninterrupted solve; corrupted or truncated checkpoints and corrupted
 * partial slabs are detected and the solve starts afresh; one solve a
 * target at a time.
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"

static char tmpdir[256];

static void problem(jdt_problem *p)
{
    ck_assert_int_eq(jdt_problem_preset(p, "paper", NULL), JDT_OK);
    p->interp = JDT_INTERP_NEAREST;
    p->grid.theta3.n = 1481;
    p->grid.stages = 151;
}

static void same_file(const char *a, const char *b)
{
    unsigned char *x, *y;
    long lx, ly;
    ck_assert_int_eq(test_read_file(a, &x, &lx), 0);
    ck_assert_int_eq(test_read_file(b, &y, &ly), 0);
    ck_assert_int_eq(lx, ly);
    ck_assert_msg(memcmp(x, y, (size_t)lx) == 0, "%s and %s differ", a, b);
    free(x);
    free(y);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void sleep_ms(long ms)
{
    struct timespec ts;
    ts.tv_sec = ms / 1000;
    ts.tv_nsec = (ms % 1000) * 1000000L;
    while (nanosleep(&ts, &ts) && errno == EINTR)
        ;
}

typedef struct report {
    int fd;        /* pipe to the parent, -1 in-process */
    int *resumed;  /* the solve's resumed_from */
    int sent;
    int cancel_at; /* cancel after this many stages (0: never) */
    int sleep_ms;
} report;

static int on_progress(void *ud, int32_t done, int32_t total)
{
    report *r = (report *)ud;
    (void)total;
    if (r->fd >= 0 && !r->sent) {
        const int v = *r->resumed;
        if (write(r->fd, &v, sizeof v) != (ssize_t)sizeof v)
            _exit(3);
        r->sent = 1;
    }
    if (r->sleep_ms)
        sleep_ms(r->sleep_ms);
    return r->cancel_at && done >= r->cancel_at;
}

static void paths(char *out, char *ref, char *part, char *ck, size_t n)
{
    snprintf(out, n, "%s/out.jdtp", tmpdir);
    snprintf(ref, n, "%s/ref.jdtp", tmpdir);
    snprintf(part, n, "%s/.out.jdtp.partial", tmpdir);
    snprintf(ck, n, "%s/.out.jdtp.ckpt", tmpdir);
}

START_TEST(sigkill_and_resume)
{
    jdt_problem p;
    jdt_solve_options o;
    char out[300], ref[300], part[300], ck[300];
    int round, resumed_rounds = 0, killed = 0, finished = 0, resumed = -2;
    unsigned seed = 12345;
    double ref_ms;
    problem(&p);
    paths(out, ref, part, ck, sizeof out);
    jdt_solve_options_init(&o);
    o.threads = 1;
    o.checkpoint_s = -1.0; /* the uninterrupted reference: no checkpoints */
    {
        /* its time sets the kill times, so that the rounds make progress
         * on a slow or loaded machine (a sanitizer build, tests running
         * beside) as on a fast one */
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        ck_assert_int_eq(jdt_solve(&p, ref, &o, NULL, NULL), JDT_OK);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        ref_ms = (double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-6;
    }
    for (round = 0; round < 12 && !finished; round++) {
        int fds[2], st, v = -2;
        pid_t pid;
        long ms;
        ck_assert_int_eq(pipe(fds), 0);
        pid = fork();
        ck_assert_int_ge(pid, 0);
        if (pid == 0) {
            report r = {0};
            int got = -2;
            close(fds[0]);
            r.fd = fds[1];
            r.resumed = &got;
            /* even rounds with the default kernel (on AVX-512, a lane a
             * node: its band tables are rebuilt from the resumed
             * cost-to-go), odd rounds with the node-by-node kernel's chunk
             * pruning (its window table likewise); the bytes must not
             * change */
            if (round % 2) {
                setenv("JDT_KERNEL", "nodes", 1);
                setenv("JDT_PRUNE", "1", 1);
            }
            jdt_solve_options_init(&o);
            o.threads = 1;
            o.resume = 1;
            o.checkpoint_s = 0.0; /* every stage */
            o.resumed_from = &got;
            o.progress = on_progress;
            o.userdata = &r;
            _exit(jdt_solve(&p, out, &o, NULL, NULL) == JDT_OK ? 0 : 1);
        }
        close(fds[1]);
        seed = seed * 1103515245u + 12345u;
        /* 3% to 18% of the uninterrupted solve (30 to 430 ms before this
         * scaling: too short once, under load, for any round to finish a
         * stage); at least 30 ms */
        ms = (long)(ref_ms * (0.03 + 0.15 * (double)((seed >> 8) % 1000u) / 1000.0));
        if (ms < 30)
            ms = 30;
        sleep_ms(ms);
        kill(pid, SIGKILL);
        ck_assert_int_eq(waitpid(pid, &st, 0), pid);
        if (read(fds[0], &v, sizeof v) == (ssize_t)sizeof v && v >= 0)
            resumed_rounds++;
        close(fds[0]);
        if (WIFSIGNALED(st)) {
            killed++;
            ck_assert(!exists(out)); /* never a partial file at the target */
        } else {
            ck_assert_int_eq(WEXITSTATUS(st), 0);
            finished = 1;
        }
    }
    /* finish in-process */
    jdt_solve_options_init(&o);
    o.threads = 1;
    o.resume = 1;
    o.resumed_from = &resumed;
    ck_assert_int_eq(jdt_solve(&p, out, &o, NULL, NULL), JDT_OK);
    fprintf(stderr, "resume: %d rounds killed, %d of the runs resumed from a "
                    "checkpoint, the last from stage %d\n",
            killed, resumed_rounds, resumed);
    ck_assert_int_ge(killed, 3);
    ck_assert_int_ge(resumed_rounds, 2);
    same_file(out, ref);
    ck_assert(!exists(part) && !exists(ck)); /* nothing left behind */
    unlink(out);
    unlink(ref);
}
END_TEST

/* Cancel half-way with resume on: the partial file and checkpoint stay. */
static void cancel_half(const jdt_problem *p, const char *out)
{
    jdt_solve_options o;
    report r = {0};
    jdt_error e;
    int got = -2;
    r.fd = -1;
    r.resumed = &got;
    r.cancel_at = p->grid.stages / 2;
    jdt_solve_options_init(&o);
    o.resume = 1;
    o.checkpoint_s = 0.0;
    o.resumed_from = &got;
    o.progress = on_progress;
    o.userdata = &r;
    ck_assert_int_eq(jdt_solve(p, out, &o, NULL, &e), JDT_E_CANCELLED);
    ck_assert_ptr_nonnull(strstr(e.message, "resumable"));
}

static int resume_once(const jdt_problem *p, const char *out)
{
    jdt_solve_options o;
    int got = -2;
    jdt_solve_options_init(&o);
    o.resume = 1;
    o.resumed_from = &got;
    ck_assert_int_eq(jdt_solve(p, out, &o, NULL, NULL), JDT_OK);
    return got;
}

static void flip_byte(const char *path, long at)
{
    int fd = open(path, O_RDWR);
    unsigned char b;
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(pread(fd, &b, 1, at), 1);
    b ^= 0x5a;
    ck_assert_int_eq(pwrite(fd, &b, 1, at), 1);
    close(fd);
}

START_TEST(corrupt_checkpoints_restart)
{
    jdt_problem p;
    jdt_solve_options o;
    char out[300], ref[300], part[300], ck[300];
    struct stat st;
    int k;
    problem(&p);
    p.grid.theta3.n = 741;
    p.grid.stages = 61;
    paths(out, ref, part, ck, sizeof out);
    jdt_solve_options_init(&o);
    ck_assert_int_eq(jdt_solve(&p, ref, &o, NULL, NULL), JDT_OK);

    /* intact: resumes from the cancelled stage */
    cancel_half(&p, out);
    ck_assert(exists(part) && exists(ck) && !exists(out));
    k = resume_once(&p, out);
    ck_assert_int_eq(k, p.grid.stages - p.grid.stages / 2);
    same_file(out, ref);
    unlink(out);

    /* one slot corrupted: the other is used; the two slots hold stages K
     * (the newest) and K + 1, so corrupting each in turn resumes once from
     * each */
    {
        const int K = p.grid.stages - p.grid.stages / 2;
        int slot, got[2];
        for (slot = 0; slot < 2; slot++) {
            cancel_half(&p, out);
            ck_assert_int_eq(stat(ck, &st), 0);
            flip_byte(ck, (long)slot * ((long)st.st_size / 2) + 64 +
                              4L * p.grid.stages + 1000);
            got[slot] = resume_once(&p, out);
            same_file(out, ref);
            unlink(out);
        }
        ck_assert_msg((got[0] == K && got[1] == K + 1) ||
                          (got[0] == K + 1 && got[1] == K),
                      "resumed from %d and %d, expected %d and %d", got[0],
                      got[1], K, K + 1);
    }

    /* truncated checkpoint: a fresh start */
    cancel_half(&p, out);
    ck_assert_int_eq(truncate(ck, 100), 0);
    ck_assert_int_eq(resume_once(&p, out), -1);
    same_file(out, ref);
    unlink(out);

    /* a corrupted slab in the partial file: a fresh start */
    cancel_half(&p, out);
    flip_byte(part, 4096 + (long)(p.grid.stages - 1) * 741L * 101L * 2L + 77);
    ck_assert_int_eq(resume_once(&p, out), -1);
    same_file(out, ref);
    unlink(out);

    /* a checkpoint of another problem is not used */
    cancel_half(&p, out);
    p.robot.mass[2] += 0.5;
    ck_assert_int_eq(resume_once(&p, out), -1);
    ck_assert(!exists(part) && !exists(ck));
    unlink(out);
    unlink(ref);
}
END_TEST

START_TEST(one_solve_a_target)
{
    jdt_problem p;
    char out[300], ref[300], part[300], ck[300];
    jdt_error e;
    pid_t pid;
    int st, tries;
    problem(&p);
    p.grid.theta3.n = 741;
    paths(out, ref, part, ck, sizeof out);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        jdt_solve_options o;
        report r = {0};
        r.fd = -1;
        r.sleep_ms = 100; /* slow: holds the lock for seconds */
        jdt_solve_options_init(&o);
        o.threads = 1; /* an OpenMP pool does not survive fork() */
        o.progress = on_progress;
        o.userdata = &r;
        r.resumed = &st;
        o.resumed_from = &st;
        _exit(jdt_solve(&p, out, &o, NULL, NULL) == JDT_OK ? 0 : 1);
    }
    for (tries = 0; tries < 200 && !exists(part); tries++)
        sleep_ms(10);
    ck_assert(exists(part));
    sleep_ms(50);
    ck_assert_int_eq(jdt_solve(&p, out, NULL, NULL, &e), JDT_E_BUSY);
    ck_assert_ptr_nonnull(strstr(e.message, "out.jdtp"));
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    /* the killed solve's lock is gone with it: a new solve proceeds */
    ck_assert_int_eq(jdt_solve(&p, out, NULL, NULL, &e), JDT_OK);
    ck_assert(!exists(part));
    unlink(out);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("resume");
    TCase *tc = tcase_create("resume");
    int rc;
    test_tmpdir(tmpdir, sizeof tmpdir, "resume");
    tcase_add_test(tc, sigkill_and_resume);
    tcase_add_test(tc, corrupt_checkpoints_restart);
    tcase_add_test(tc, one_solve_a_target);
    suite_add_tcase(s, tc);
    rc = test_run(s);
    rmdir(tmpdir);
    return rc;
}
