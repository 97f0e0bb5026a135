/*
 * test-errors.c - every bad input of the libjdt public API.
 *
 * Each case starts from the "paper" preset (shrunk to a small grid where a
 * solve is needed), perturbs one field or argument, and asserts
 *   - the exact status code, both as the return value and in jdt_error.code;
 *   - that jdt_error.message names the offending field (or argument) and
 *     shows its value the way the library prints it (%.17g for doubles).
 *
 * Files are written under a fresh mkdtemp() directory that main() removes.
 * Corrupted policy files are made from a good one; where a check comes after
 * the header CRC the test recomputes the CRC with its own bitwise CRC-32C, so
 * that the intended check is the one that fires.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <jdt.h>

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* ------------------------------------------------------------------------ */
/* Helpers                                                                   */
/* ------------------------------------------------------------------------ */

static char tmpdir[4096]; /* created by main() */

static void tmp_path(char *out, size_t n, const char *name)
{
    int k = snprintf(out, n, "%s/%s", tmpdir, name);
    ck_assert_msg(k > 0 && (size_t)k < n, "path too long");
}

/* A fresh, empty subdirectory of tmpdir. */
static void tmp_subdir(char *out, size_t n, const char *name)
{
    tmp_path(out, n, name);
    ck_assert_msg(mkdir(out, 0755) == 0, "mkdir %s: %s", out, strerror(errno));
}

static void err_reset(jdt_error *e)
{
    e->code = 12345;
    memset(e->message, 'X', sizeof e->message - 1);
    e->message[sizeof e->message - 1] = '\0';
}

static void fmt_g(char *out, size_t n, double v) { snprintf(out, n, "%.17g", v); }

/* rc and e->code are `want`; the message holds every non-NULL needle. */
static void expect_err(const char *label, int rc, const jdt_error *e, int want,
                       const char *n1, const char *n2, const char *n3)
{
    const char *need[3];
    int i;
    need[0] = n1;
    need[1] = n2;
    need[2] = n3;
    ck_assert_msg(rc == want, "%s: returned %d (%s), expected %d (%s); message: %s",
                  label, rc, jdt_status_name(rc) ? jdt_status_name(rc) : "?", want,
                  jdt_status_name(want), e->message);
    ck_assert_msg(e->code == want, "%s: err.code = %d, expected %d", label,
                  e->code, want);
    ck_assert_msg(memchr(e->message, '\0', sizeof e->message) != NULL,
                  "%s: message is not NUL-terminated", label);
    ck_assert_msg(e->message[0] != 'X' && e->message[0] != '\0',
                  "%s: message not set", label);
    for (i = 0; i < 3; i++)
        if (need[i])
            ck_assert_msg(strstr(e->message, need[i]) != NULL,
                          "%s: message \"%s\" does not contain \"%s\"", label,
                          e->message, need[i]);
}

static void expect_ok(const char *label, int rc, const jdt_error *e)
{
    ck_assert_msg(rc == JDT_OK, "%s: returned %d (%s): %s", label, rc,
                  jdt_status_name(rc) ? jdt_status_name(rc) : "?", e->message);
}

static void paper(jdt_problem *p)
{
    jdt_error e;
    int rc = jdt_problem_preset(p, "paper", &e);
    expect_ok("preset paper", rc, &e);
}

/* The paper problem on a grid small enough to solve in milliseconds (and
 * solvable: it has an admissible motion from the start). */
static void small(jdt_problem *p)
{
    paper(p);
    p->grid.theta3.n = 21;
    p->grid.dtheta3.n = 11;
    p->grid.tau3.n = 21;
    p->grid.stages = 11;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Number of entries of dir other than "." and ".."; the first one that is
 * not `allowed` (may be NULL) is copied to `stray`. */
static int dir_count(const char *dir, const char *allowed, char *stray,
                     size_t n)
{
    DIR *d = opendir(dir);
    struct dirent *de;
    int count = 0;
    ck_assert_msg(d != NULL, "opendir %s: %s", dir, strerror(errno));
    if (stray && n)
        stray[0] = '\0';
    while ((de = readdir(d)) != NULL) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        count++;
        if (stray && n && !stray[0] && (!allowed || strcmp(de->d_name, allowed)))
            snprintf(stray, n, "%s", de->d_name);
    }
    closedir(d);
    return count;
}

static void expect_dir_holds_only(const char *label, const char *dir,
                                  const char *allowed)
{
    char stray[512];
    const int count = dir_count(dir, allowed, stray, sizeof stray);
    ck_assert_msg(!stray[0], "%s: stray entry \"%s\" left in the directory",
                  label, stray);
    ck_assert_msg(count == (allowed ? 1 : 0), "%s: directory holds %d entries",
                  label, count);
}

static unsigned char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long n;
    ck_assert_msg(f != NULL, "fopen %s: %s", path, strerror(errno));
    ck_assert(fseek(f, 0, SEEK_END) == 0);
    n = ftell(f);
    ck_assert(n >= 0);
    ck_assert(fseek(f, 0, SEEK_SET) == 0);
    buf = malloc((size_t)n + 1);
    ck_assert(buf != NULL);
    ck_assert(fread(buf, 1, (size_t)n, f) == (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return buf;
}

static void write_file(const char *path, const void *buf, size_t len)
{
    FILE *f = fopen(path, "wb");
    ck_assert_msg(f != NULL, "fopen %s: %s", path, strerror(errno));
    if (len)
        ck_assert(fwrite(buf, 1, len, f) == len);
    ck_assert(fclose(f) == 0);
}

static void solve_ok(const jdt_problem *p, const char *path)
{
    jdt_error e;
    double c = NAN;
    int rc;
    err_reset(&e);
    rc = jdt_solve(p, path, NULL, &c, &e);
    expect_ok("solve", rc, &e);
    ck_assert_msg(isfinite(c), "cost0 = %g", c);
}

/* A good small policy at tmpdir/name; returns its bytes. */
static unsigned char *good_policy(const char *name, char *path, size_t n,
                                  size_t *len)
{
    jdt_problem p;
    small(&p);
    tmp_path(path, n, name);
    solve_ok(&p, path);
    return read_file(path, len);
}

/* The policy at path does not open (it is absent or refused). */
static void expect_no_policy(const char *label, const char *path)
{
    jdt_policy *pol = (jdt_policy *)(uintptr_t)1;
    jdt_error e;
    int rc;
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    ck_assert_msg(rc != JDT_OK, "%s: a policy at %s opens", label, path);
    ck_assert_msg(pol == NULL, "%s: *out not NULL on failure", label);
    expect_err(label, rc, &e, JDT_E_OPEN, NULL, NULL, NULL);
}

/* Bitwise CRC-32C (Castagnoli, reflected 0x82F63B78). */
static uint32_t my_crc32c(const unsigned char *b, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= b[i];
        for (k = 0; k < 8; k++)
            c = (c >> 1) ^ (0x82F63B78u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

#define HDR 4096u
#define HDR_CRC_AT 4092u

static uint32_t hdr_crc(const unsigned char *b)
{
    uint32_t c;
    memcpy(&c, b + HDR_CRC_AT, 4);
    return c;
}

static void hdr_fix_crc(unsigned char *b)
{
    const uint32_t c = my_crc32c(b, HDR_CRC_AT);
    memcpy(b + HDR_CRC_AT, &c, 4);
}

/* Write buf to tmpdir/name and try to open it. */
static int open_variant(const char *name, const unsigned char *buf, size_t len,
                        jdt_policy **pol, jdt_error *e, char *path, size_t n)
{
    tmp_path(path, n, name);
    write_file(path, buf, len);
    err_reset(e);
    *pol = (jdt_policy *)(uintptr_t)1;
    return jdt_policy_open(path, pol, e);
}

/* ------------------------------------------------------------------------ */
/* Status table                                                              */
/* ------------------------------------------------------------------------ */

typedef struct status_row {
    const char *name;
    int value;
    const char *text;
} status_row;

static const status_row status_rows[] = {
#define ROW(name, value, text) {"JDT_" #name, value, text},
    JDT_STATUS_MAP(ROW)
#undef ROW
};
#define N_STATUS ((int)(sizeof status_rows / sizeof status_rows[0]))

START_TEST(status_table)
{
    int i, j;
    ck_assert_int_eq(status_rows[0].value, JDT_OK);
    for (i = 0; i < N_STATUS; i++) {
        const status_row *r = &status_rows[i];
        const char *s = jdt_strerror(r->value);
        const char *nm = jdt_status_name(r->value);
        for (j = 0; j < i; j++)
            ck_assert_msg(status_rows[j].value != r->value,
                          "%s and %s share the value %d", status_rows[j].name,
                          r->name, r->value);
        ck_assert_msg(r->value <= 0 && r->value > JDT__STATUS_END,
                      "%s = %d is outside (JDT__STATUS_END, 0]", r->name,
                      r->value);
        ck_assert_msg(s != NULL && strcmp(s, "unknown error") != 0,
                      "jdt_strerror(%s) = \"%s\"", r->name, s ? s : "(null)");
        ck_assert_str_eq(s, r->text);
        ck_assert_msg(nm != NULL, "jdt_status_name(%s) is NULL", r->name);
        ck_assert_str_eq(nm, r->name);
    }
    /* the table is dense: every value in (END, 0] is a code */
    ck_assert_int_eq(N_STATUS, -JDT__STATUS_END);
    ck_assert_str_eq(jdt_strerror(JDT__STATUS_END), "unknown error");
    ck_assert_str_eq(jdt_strerror(1), "unknown error");
    ck_assert_str_eq(jdt_strerror(-1000), "unknown error");
    ck_assert_ptr_eq(jdt_status_name(JDT__STATUS_END), NULL);
    ck_assert_ptr_eq(jdt_status_name(1), NULL);
    ck_assert_ptr_eq(jdt_status_name(-1000), NULL);
}
END_TEST

START_TEST(version_string)
{
    char want[64];
    snprintf(want, sizeof want, "%d.%d.%d", JDT_VERSION_MAJOR,
             JDT_VERSION_MINOR, JDT_VERSION_PATCH);
    ck_assert_str_eq(jdt_version(), want);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* jdt_problem_validate: one field at a time                                 */
/* ------------------------------------------------------------------------ */

enum { K_NONE, K_DBL, K_I32, K_INT };

typedef struct vcase {
    const char *label;
    int kind;
    size_t off;
    double v;
    int kind2; /* optional second field set together (e.g. inverted bounds) */
    size_t off2;
    double v2;
    int want;
    const char *field; /* must appear in the message */
} vcase;

#define OFF(member) offsetof(jdt_problem, member)
#define D1(lbl, m, val, code, fld) {lbl, K_DBL, OFF(m), val, K_NONE, 0, 0, code, fld}
#define I1(lbl, m, val, code, fld) {lbl, K_I32, OFF(m), val, K_NONE, 0, 0, code, fld}
#define N1(lbl, m, val, code, fld) {lbl, K_INT, OFF(m), val, K_NONE, 0, 0, code, fld}
#define D2(lbl, m, val, m2, val2, code, fld) \
    {lbl, K_DBL, OFF(m), val, K_DBL, OFF(m2), val2, code, fld}

#define BAD_POS(what, m, code, fld)                                            \
    D1(what " = NaN", m, NAN, code, fld), D1(what " = +inf", m, INFINITY, code, fld), \
    D1(what " = -inf", m, -INFINITY, code, fld), D1(what " = 0", m, 0.0, code, fld),  \
    D1(what " = -1", m, -1.0, code, fld), D1(what " = -0.0", m, -0.0, code, fld)

#define BAD_AXIS(ax)                                                           \
    D1("grid." #ax ".min = NaN", grid.ax.min, NAN, JDT_E_BOUNDS, "grid." #ax), \
    D1("grid." #ax ".max = NaN", grid.ax.max, NAN, JDT_E_BOUNDS, "grid." #ax), \
    D1("grid." #ax ".min = -inf", grid.ax.min, -INFINITY, JDT_E_BOUNDS, "grid." #ax), \
    D1("grid." #ax ".max = +inf", grid.ax.max, INFINITY, JDT_E_BOUNDS, "grid." #ax), \
    D2("grid." #ax " inverted", grid.ax.min, 0.75, grid.ax.max, -0.25,        \
       JDT_E_BOUNDS, "grid." #ax),                                             \
    D2("grid." #ax " empty (min == max)", grid.ax.min, 0.5, grid.ax.max, 0.5, \
       JDT_E_BOUNDS, "grid." #ax),                                             \
    D2("grid." #ax " step overflows", grid.ax.min, -1e308, grid.ax.max, 1e308, \
       JDT_E_BOUNDS, "grid." #ax),                                             \
    I1("grid." #ax ".n = 1", grid.ax.n, 1, JDT_E_GRID_SIZE, "grid." #ax ".n"), \
    I1("grid." #ax ".n = 0", grid.ax.n, 0, JDT_E_GRID_SIZE, "grid." #ax ".n"), \
    I1("grid." #ax ".n = -3", grid.ax.n, -3, JDT_E_GRID_SIZE, "grid." #ax ".n"), \
    I1("grid." #ax ".n = INT32_MIN", grid.ax.n, INT32_MIN, JDT_E_GRID_SIZE,   \
       "grid." #ax ".n")

static const vcase vcases[] = {
    BAD_POS("robot.length[0]", robot.length[0], JDT_E_LENGTH, "robot.length[0]"),
    BAD_POS("robot.length[1]", robot.length[1], JDT_E_LENGTH, "robot.length[1]"),
    BAD_POS("robot.length[2]", robot.length[2], JDT_E_LENGTH, "robot.length[2]"),
    BAD_POS("robot.mass[0]", robot.mass[0], JDT_E_MASS, "robot.mass[0]"),
    BAD_POS("robot.mass[1]", robot.mass[1], JDT_E_MASS, "robot.mass[1]"),
    BAD_POS("robot.mass[2]", robot.mass[2], JDT_E_MASS, "robot.mass[2]"),
    BAD_POS("path.duration", path.duration, JDT_E_DURATION, "path.duration"),
    N1("path.profile = 2", path.profile, 2, JDT_E_PROFILE, "path.profile"),
    N1("path.profile = -1", path.profile, -1, JDT_E_PROFILE, "path.profile"),
    D1("path.start[0] = NaN", path.start[0], NAN, JDT_E_POINT, "path.start[0]"),
    D1("path.start[1] = NaN", path.start[1], NAN, JDT_E_POINT, "path.start[1]"),
    D1("path.end[0] = NaN", path.end[0], NAN, JDT_E_POINT, "path.end[0]"),
    D1("path.end[1] = NaN", path.end[1], NAN, JDT_E_POINT, "path.end[1]"),
    D1("path.start[0] = +inf", path.start[0], INFINITY, JDT_E_POINT, "path.start[0]"),
    D1("path.start[1] = -inf", path.start[1], -INFINITY, JDT_E_POINT, "path.start[1]"),
    D1("path.end[0] = -inf", path.end[0], -INFINITY, JDT_E_POINT, "path.end[0]"),
    D1("path.end[1] = +inf", path.end[1], INFINITY, JDT_E_POINT, "path.end[1]"),
    BAD_AXIS(theta3),
    BAD_AXIS(dtheta3),
    BAD_AXIS(tau3),
    I1("grid.stages = 1", grid.stages, 1, JDT_E_GRID_SIZE, "grid.stages"),
    I1("grid.stages = 0", grid.stages, 0, JDT_E_GRID_SIZE, "grid.stages"),
    I1("grid.stages = -5", grid.stages, -5, JDT_E_GRID_SIZE, "grid.stages"),
    I1("grid.tau3.n = 32768", grid.tau3.n, 32768, JDT_E_CONTROL_COUNT, "grid.tau3.n"),
    I1("grid.tau3.n = INT32_MAX", grid.tau3.n, INT32_MAX, JDT_E_CONTROL_COUNT,
       "grid.tau3.n"),
    N1("criterion = 2", criterion, 2, JDT_E_CRITERION, "criterion"),
    N1("criterion = -1", criterion, -1, JDT_E_CRITERION, "criterion"),
    N1("interp = 2", interp, 2, JDT_E_INTERP, "interp"),
    N1("interp = -1", interp, -1, JDT_E_INTERP, "interp"),
    N1("elbow = 0", elbow, 0, JDT_E_ELBOW, "elbow"),
    N1("elbow = 2", elbow, 2, JDT_E_ELBOW, "elbow"),
    N1("elbow = -2", elbow, -2, JDT_E_ELBOW, "elbow"),
    D1("sing_min = NaN", sing_min, NAN, JDT_E_THRESHOLD, "sing_min"),
    D1("sing_min = 0", sing_min, 0.0, JDT_E_THRESHOLD, "sing_min"),
    D1("sing_min = 1.5", sing_min, 1.5, JDT_E_THRESHOLD, "sing_min"),
    D1("sing_min = 1", sing_min, 1.0, JDT_E_THRESHOLD, "sing_min"),
    D1("sing_min = -0.25", sing_min, -0.25, JDT_E_THRESHOLD, "sing_min"),
    D1("sing_min = +inf", sing_min, INFINITY, JDT_E_THRESHOLD, "sing_min"),
    D1("a1_min = 0", a1_min, 0.0, JDT_E_THRESHOLD, "a1_min"),
    D1("a1_min = -1", a1_min, -1.0, JDT_E_THRESHOLD, "a1_min"),
    D1("a1_min = NaN", a1_min, NAN, JDT_E_THRESHOLD, "a1_min"),
    D1("a1_min = +inf", a1_min, INFINITY, JDT_E_THRESHOLD, "a1_min"),
    D1("terminal_tol = -1", terminal_tol, -1.0, JDT_E_THRESHOLD, "terminal_tol"),
    D1("terminal_tol = NaN", terminal_tol, NAN, JDT_E_THRESHOLD, "terminal_tol"),
    D1("terminal_tol = +inf", terminal_tol, INFINITY, JDT_E_THRESHOLD, "terminal_tol"),
    /* the preset grid is theta3 in [-pi/2, pi/2], dtheta3 in [-pi, pi] */
    D1("start_theta3 below the grid", start_theta3, -2.0, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
    D1("start_theta3 above the grid", start_theta3, 2.0, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
    D1("start_dtheta3 below the grid", start_dtheta3, -3.5, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
    D1("start_dtheta3 above the grid", start_dtheta3, 3.5, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
    D1("start_theta3 = NaN", start_theta3, NAN, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
    D1("start_dtheta3 = +inf", start_dtheta3, INFINITY, JDT_E_START_OUTSIDE,
       "start (theta3, dtheta3)"),
};
#define N_VCASES ((int)(sizeof vcases / sizeof vcases[0]))

static void set_field(jdt_problem *p, int kind, size_t off, double v)
{
    unsigned char *b = (unsigned char *)p + off;
    if (kind == K_DBL) {
        memcpy(b, &v, sizeof v);
    } else if (kind == K_I32) {
        const int32_t x = (int32_t)v;
        memcpy(b, &x, sizeof x);
    } else if (kind == K_INT) {
        const int x = (int)v;
        memcpy(b, &x, sizeof x);
    }
}

static void fmt_value(char *out, size_t n, int kind, double v)
{
    if (kind == K_DBL)
        fmt_g(out, n, v);
    else
        snprintf(out, n, "%ld", (long)v);
}

START_TEST(validate_field)
{
    const vcase *c = &vcases[_i];
    jdt_problem p;
    jdt_error e;
    char v1[64], v2[64];
    int rc;
    paper(&p);
    err_reset(&e);
    expect_ok("paper preset validates", jdt_problem_validate(&p, &e), &e);
    set_field(&p, c->kind, c->off, c->v);
    set_field(&p, c->kind2, c->off2, c->v2);
    fmt_value(v1, sizeof v1, c->kind, c->v);
    fmt_value(v2, sizeof v2, c->kind2, c->v2);
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err(c->label, rc, &e, c->want, c->field, v1,
               c->kind2 != K_NONE ? v2 : NULL);
    /* the same code without an error report */
    ck_assert_msg(jdt_problem_validate(&p, NULL) == c->want,
                  "%s: different code with err == NULL", c->label);
}
END_TEST

/* Every bad problem is refused by jdt_solve with the same code, and no file
 * appears. */
START_TEST(solve_refuses_field)
{
    const vcase *c = &vcases[_i];
    jdt_problem p;
    jdt_error e;
    char path[4200], v1[64];
    double cost = 42.0;
    int rc;
    small(&p);
    set_field(&p, c->kind, c->off, c->v);
    set_field(&p, c->kind2, c->off2, c->v2);
    fmt_value(v1, sizeof v1, c->kind, c->v);
    tmp_path(path, sizeof path, "refused.jdtp");
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, &cost, &e);
    expect_err(c->label, rc, &e, c->want, c->field, v1, NULL);
    ck_assert_msg(!file_exists(path), "%s: jdt_solve left a file", c->label);
    ck_assert_msg(cost == 42.0, "%s: cost0 written on failure", c->label);
}
END_TEST

START_TEST(validate_control_count_limit)
{
    jdt_problem p;
    jdt_error e;
    int rc;
    paper(&p);
    p.grid.tau3.n = 32767;
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_ok("tau3.n = 32767 validates", rc, &e);
    p.grid.tau3.n = 32768;
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("tau3.n = 32768", rc, &e, JDT_E_CONTROL_COUNT, "grid.tau3.n",
               "32768", NULL);
}
END_TEST

/* Sizes whose product overflows: each case must give JDT_E_GRID_OVERFLOW,
 * whatever the arithmetic does inside. */
static const struct overflow_case {
    const char *label;
    int32_t nth, nw, stages;
} overflow_cases[] = {
    {"INT32_MAX^3", INT32_MAX, INT32_MAX, INT32_MAX},
    {"INT32_MAX x INT32_MAX x 2", INT32_MAX, INT32_MAX, 2},
    {"INT32_MAX x 2 x INT32_MAX", INT32_MAX, 2, INT32_MAX},
    /* 2^30 * 2^30 * 2^4 = 2^64 elements: caught by the node count */
    {"2^30 x 2^30 x 16", 1073741824, 1073741824, 16},
    /* 2^30 * 2^29 * 32 = 2^64 elements: a 64-bit product wraps to 0 */
    {"2^30 x 2^29 x 32 (64-bit product wraps to 0)", 1073741824, 536870912, 32},
    /* 2^30 * 2^29 * 33: the product wraps to 2^59 */
    {"2^30 x 2^29 x 33 (64-bit product wraps to 2^59)", 1073741824, 536870912,
     33},
    /* (2^60 - 1) nodes x 2 stages: 2^62 bytes of controls plus 2^63 bytes
     * of stage-0 cost exceed a signed 64-bit file offset */
    {"(2^30-1) x (2^30+1) x 2 (file size > INT64_MAX)", 1073741823, 1073741825,
     2},
};
#define N_OVERFLOW ((int)(sizeof overflow_cases / sizeof overflow_cases[0]))

START_TEST(validate_grid_overflow)
{
    const struct overflow_case *c = &overflow_cases[_i];
    jdt_problem p;
    jdt_error e;
    char n1[32];
    int rc;
    paper(&p);
    p.grid.theta3.n = c->nth;
    p.grid.dtheta3.n = c->nw;
    p.grid.stages = c->stages;
    snprintf(n1, sizeof n1, "%ld", (long)c->nth);
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err(c->label, rc, &e, JDT_E_GRID_OVERFLOW, "grid", n1, NULL);
}
END_TEST

/* A start theta3 inside the grid where the IK fails or is singular. */
START_TEST(validate_start_infeasible)
{
    jdt_problem p;
    jdt_error e;
    jdt_resolved r;
    double th = NAN;
    char v[64];
    int i, rc, found = 0;
    paper(&p);
    for (i = 0; i <= 200 && !found; i++) {
        const double t3 = p.grid.theta3.min +
                          (p.grid.theta3.max - p.grid.theta3.min) * i / 200.0;
        rc = jdt_resolve(&p, 0.0, t3, p.start_dtheta3, &r, &e);
        if (rc == JDT_E_INFEASIBLE) {
            th = t3;
            found = 1;
        } else {
            ck_assert_msg(rc == JDT_OK, "resolve(theta3 = %g) = %d: %s", t3, rc,
                          e.message);
        }
    }
    ck_assert_msg(found, "the scan found no infeasible start theta3");
    p.start_theta3 = th;
    fmt_g(v, sizeof v, th);
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("infeasible start", rc, &e, JDT_E_START_INFEASIBLE,
               "start theta3", v, NULL);
}
END_TEST

START_TEST(validate_unreachable)
{
    jdt_problem p;
    jdt_error e;
    char v[64], reach[64];
    int rc;
    /* end point beyond l1 + l2 + l3 */
    paper(&p);
    p.path.end[0] = 3.0;
    p.path.end[1] = 0.0;
    fmt_g(reach, sizeof reach,
          p.robot.length[0] + p.robot.length[1] + p.robot.length[2]);
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("end beyond reach", rc, &e, JDT_E_UNREACHABLE, "path.end",
               "(3, 0)", reach);
    /* start point beyond reach as well */
    paper(&p);
    p.path.start[0] = 0.0;
    p.path.start[1] = -2.5;
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("start beyond reach", rc, &e, JDT_E_UNREACHABLE,
               "path.start", "(0, -2.5)", reach);
    /* l1 > l2 + l3: an inner hole of radius l1 - l2 - l3 = 1.1 (the ends
     * lie in the annulus, the middle of the line passes 0.5 m from the
     * base) */
    paper(&p);
    p.robot.length[0] = 2.0;
    p.robot.length[1] = 0.5;
    p.robot.length[2] = 0.4;
    p.path.start[0] = 2.0;
    p.path.start[1] = 0.5;
    p.path.end[0] = -2.0;
    p.path.end[1] = 0.5;
    fmt_g(v, sizeof v, 2.0 - 0.5 - 0.4);
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("path through the inner hole", rc, &e, JDT_E_UNREACHABLE,
               "passes 0.5 m", v, NULL);
    /* the same with l3 the long link */
    paper(&p);
    p.robot.length[0] = 0.5;
    p.robot.length[1] = 0.4;
    p.robot.length[2] = 2.0;
    p.path.start[0] = 2.0;
    p.path.start[1] = 0.5;
    p.path.end[0] = -2.0;
    p.path.end[1] = 0.5;
    err_reset(&e);
    rc = jdt_problem_validate(&p, &e);
    expect_err("path through the inner hole (long l3)", rc, &e,
               JDT_E_UNREACHABLE, "passes 0.5 m", v, NULL);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* NULL arguments                                                            */
/* ------------------------------------------------------------------------ */

#define EXPECT_NULL(label, call, argname)                                     \
    do {                                                                      \
        err_reset(&e);                                                        \
        rc = (call);                                                          \
        expect_err(label, rc, &e, JDT_E_NULL, argname " is NULL", NULL, NULL); \
    } while (0)

START_TEST(null_arguments)
{
    jdt_problem p;
    jdt_error e;
    jdt_resolved res;
    jdt_policy *pol = NULL;
    jdt_trace_row rows[16];
    jdt_trace_summary sum;
    const int16_t *data;
    int32_t dims[3];
    double q[3] = {0.1, 0.2, 0.3}, v3[3] = {0, 0, 0}, D[9], tip[2], J[6],
           jd[2], cost;
    char path[4200];
    size_t len;
    int rc;

    small(&p);
    EXPECT_NULL("preset(NULL)", jdt_problem_preset(NULL, "paper", &e), "problem");
    EXPECT_NULL("preset(name NULL)", jdt_problem_preset(&p, NULL, &e), "name");
    EXPECT_NULL("validate(NULL)", jdt_problem_validate(NULL, &e), "problem");
    EXPECT_NULL("robot_validate(NULL)", jdt_robot_validate(NULL, &e), "robot");
    EXPECT_NULL("inertia(robot NULL)", jdt_inertia(NULL, q, D, &e), "robot");
    EXPECT_NULL("inertia(q NULL)", jdt_inertia(&p.robot, NULL, D, &e), "q");
    EXPECT_NULL("inertia(D NULL)", jdt_inertia(&p.robot, q, NULL, &e), "D");
    EXPECT_NULL("constant_inertia(robot NULL)", jdt_constant_inertia(NULL, D, &e),
                "robot");
    EXPECT_NULL("constant_inertia(Dhat NULL)",
                jdt_constant_inertia(&p.robot, NULL, &e), "Dhat");
    EXPECT_NULL("dynamics(robot NULL)",
                jdt_dynamics(NULL, 1, q, v3, v3, D, D + 3, &e), "robot");
    EXPECT_NULL("dynamics(q NULL)",
                jdt_dynamics(&p.robot, 1, NULL, v3, v3, D, D + 3, &e), "q");
    EXPECT_NULL("dynamics(qd NULL)",
                jdt_dynamics(&p.robot, 1, q, NULL, v3, D, D + 3, &e), "qd");
    EXPECT_NULL("dynamics(qdd NULL)",
                jdt_dynamics(&p.robot, 1, q, v3, NULL, D, D + 3, &e), "qdd");
    /* tau and tau_d may be NULL */
    err_reset(&e);
    expect_ok("dynamics(tau, tau_d NULL)",
              jdt_dynamics(&p.robot, 1, q, v3, v3, NULL, NULL, &e), &e);
    EXPECT_NULL("fk(robot NULL)", jdt_fk(NULL, q, tip, &e), "robot");
    EXPECT_NULL("fk(q NULL)", jdt_fk(&p.robot, NULL, tip, &e), "q");
    EXPECT_NULL("fk(tip NULL)", jdt_fk(&p.robot, q, NULL, &e), "tip");
    EXPECT_NULL("jacobian(robot NULL)", jdt_jacobian(NULL, q, v3, J, jd, &e),
                "robot");
    EXPECT_NULL("jacobian(q NULL)", jdt_jacobian(&p.robot, NULL, v3, J, jd, &e),
                "q");
    EXPECT_NULL("jacobian(qd NULL with Jdot_qd)",
                jdt_jacobian(&p.robot, q, NULL, J, jd, &e), "qd");
    err_reset(&e);
    expect_ok("jacobian(J, Jdot_qd NULL)",
              jdt_jacobian(&p.robot, q, NULL, NULL, NULL, &e), &e);
    EXPECT_NULL("ik(robot NULL)", jdt_ik(NULL, p.path.start, 0.5, 1, q, &e),
                "robot");
    EXPECT_NULL("ik(tip NULL)", jdt_ik(&p.robot, NULL, 0.5, 1, q, &e), "tip");
    EXPECT_NULL("ik(q NULL)", jdt_ik(&p.robot, p.path.start, 0.5, 1, NULL, &e),
                "q");
    EXPECT_NULL("path_eval(NULL)", jdt_path_eval(NULL, 0.0, tip, NULL, NULL, &e),
                "path");
    err_reset(&e);
    expect_ok("path_eval(all outputs NULL)",
              jdt_path_eval(&p.path, 0.0, NULL, NULL, NULL, &e), &e);
    EXPECT_NULL("resolve(problem NULL)", jdt_resolve(NULL, 0, 0.5, 0, &res, &e),
                "problem");
    EXPECT_NULL("resolve(out NULL)", jdt_resolve(&p, 0, 0.5, 0, NULL, &e), "out");
    tmp_path(path, sizeof path, "null-args.jdtp");
    EXPECT_NULL("solve(problem NULL)", jdt_solve(NULL, path, NULL, NULL, &e),
                "problem");
    EXPECT_NULL("solve(path NULL)", jdt_solve(&p, NULL, NULL, NULL, &e),
                "output path");
    ck_assert(!file_exists(path));
    jdt_solve_options_init(NULL); /* must not crash */

    /* policy functions, on a real policy for the non-NULL arguments */
    free(good_policy("null-args.jdtp", path, sizeof path, &len));
    EXPECT_NULL("policy_open(path NULL)", jdt_policy_open(NULL, &pol, &e), "path");
    ck_assert_ptr_eq(pol, NULL);
    EXPECT_NULL("policy_open(out NULL)", jdt_policy_open(path, NULL, &e), "out");
    err_reset(&e);
    expect_ok("policy_open", jdt_policy_open(path, &pol, &e), &e);
    jdt_policy_close(NULL); /* no-op */
    EXPECT_NULL("policy_verify(NULL)", jdt_policy_verify(NULL, &e), "policy");
    EXPECT_NULL("policy_problem(policy NULL)", jdt_policy_problem(NULL, &p, &e),
                "policy");
    EXPECT_NULL("policy_problem(out NULL)", jdt_policy_problem(pol, NULL, &e),
                "out");
    EXPECT_NULL("policy_controls(policy NULL)",
                jdt_policy_controls(NULL, &data, dims, &e), "policy");
    EXPECT_NULL("policy_controls(data NULL)",
                jdt_policy_controls(pol, NULL, dims, &e), "data");
    EXPECT_NULL("policy_controls(dims NULL)",
                jdt_policy_controls(pol, &data, NULL, &e), "dims");
    EXPECT_NULL("policy_cost0(policy NULL)",
                jdt_policy_cost0(NULL, 0.5, 0.0, &cost, &e), "policy");
    EXPECT_NULL("policy_cost0(cost NULL)",
                jdt_policy_cost0(pol, 0.5, 0.0, NULL, &e), "cost");
    EXPECT_NULL("trace(policy NULL)",
                jdt_trace(NULL, 0.5, 0.0, rows, 16, &sum, &e), "policy");
    EXPECT_NULL("trace(rows NULL)", jdt_trace(pol, 0.5, 0.0, NULL, 16, &sum, &e),
                "rows");
    ck_assert_uint_eq(jdt_policy_stages(NULL), 0);
    /* summary may be NULL */
    small(&p);
    err_reset(&e);
    expect_ok("trace(summary NULL)",
              jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 16, NULL, &e),
              &e);
    /* err may be NULL everywhere */
    ck_assert_int_eq(jdt_policy_verify(NULL, NULL), JDT_E_NULL);
    ck_assert_int_eq(jdt_trace(pol, 99.0, 0.0, rows, 16, NULL, NULL),
                     JDT_E_START_OUTSIDE);
    jdt_policy_close(pol);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Other functions' bad inputs                                               */
/* ------------------------------------------------------------------------ */

START_TEST(preset_unknown)
{
    jdt_problem p;
    jdt_error e;
    const char *const *names = jdt_preset_names();
    int rc;
    err_reset(&e);
    rc = jdt_problem_preset(&p, "no-such-preset", &e);
    expect_err("unknown preset", rc, &e, JDT_E_ARGUMENT, "preset",
               "no-such-preset", NULL);
    err_reset(&e);
    rc = jdt_problem_preset(&p, "", &e);
    expect_err("empty preset name", rc, &e, JDT_E_ARGUMENT, "preset", NULL, NULL);
    err_reset(&e);
    rc = jdt_problem_preset(&p, "Paper", &e);
    expect_err("preset name is case-sensitive", rc, &e, JDT_E_ARGUMENT,
               "Paper", NULL, NULL);
    ck_assert_ptr_nonnull(names);
    ck_assert_str_eq(names[0], "paper");
}
END_TEST

START_TEST(robot_functions)
{
    jdt_robot r;
    jdt_error e;
    double q[3] = {0.1, 0.2, 0.3}, qd[3] = {0.1, 0.1, 0.1}, D[9], tip[2];
    int rc;
    jdt_problem p;
    paper(&p);
    r = p.robot;
    r.length[2] = -1.0;
    err_reset(&e);
    rc = jdt_robot_validate(&r, &e);
    expect_err("robot_validate length[2] = -1", rc, &e, JDT_E_LENGTH,
               "robot.length[2]", "-1", NULL);
    err_reset(&e);
    rc = jdt_inertia(&r, q, D, &e);
    expect_err("inertia bad robot", rc, &e, JDT_E_LENGTH, "robot.length[2]",
               "-1", NULL);
    r = p.robot;
    r.mass[1] = NAN;
    err_reset(&e);
    rc = jdt_fk(&r, q, tip, &e);
    expect_err("fk bad mass", rc, &e, JDT_E_MASS, "robot.mass[1]", "nan", NULL);
    err_reset(&e);
    rc = jdt_constant_inertia(&r, D, &e);
    expect_err("constant_inertia bad mass", rc, &e, JDT_E_MASS, "robot.mass[1]",
               "nan", NULL);
    err_reset(&e);
    rc = jdt_jacobian(&r, q, qd, D, tip, &e);
    expect_err("jacobian bad mass", rc, &e, JDT_E_MASS, "robot.mass[1]", "nan",
               NULL);
    r = p.robot;
    q[1] = NAN;
    err_reset(&e);
    rc = jdt_inertia(&r, q, D, &e);
    expect_err("inertia q[1] NaN", rc, &e, JDT_E_ARGUMENT, "q[0][1]", "nan", NULL);
    err_reset(&e);
    rc = jdt_fk(&r, q, tip, &e);
    expect_err("fk q[1] NaN", rc, &e, JDT_E_ARGUMENT, "q[0][1]", "nan", NULL);
    q[1] = 0.2;
    qd[2] = INFINITY;
    err_reset(&e);
    rc = jdt_jacobian(&r, q, qd, D, tip, &e);
    expect_err("jacobian qd[2] inf", rc, &e, JDT_E_ARGUMENT, "qd[0][2]", "inf",
               NULL);
}
END_TEST

START_TEST(dynamics_nan_row)
{
    enum { N = 8 };
    jdt_problem p;
    jdt_error e;
    double q[3 * N], qd[3 * N], qdd[3 * N], tau[3 * N], taud[3 * N];
    int i, rc;
    paper(&p);
    for (i = 0; i < 3 * N; i++) {
        q[i] = 0.1 * i;
        qd[i] = 0.05 * i;
        qdd[i] = -0.02 * i;
    }
    err_reset(&e);
    expect_ok("dynamics clean", jdt_dynamics(&p.robot, N, q, qd, qdd, tau, taud, &e),
              &e);
    q[3 * 5 + 1] = NAN;
    err_reset(&e);
    rc = jdt_dynamics(&p.robot, N, q, qd, qdd, tau, taud, &e);
    expect_err("q row 5 NaN", rc, &e, JDT_E_ARGUMENT, "q[5][1]", "nan", NULL);
    q[3 * 5 + 1] = 0.0;
    qd[3 * 5 + 2] = -INFINITY;
    err_reset(&e);
    rc = jdt_dynamics(&p.robot, N, q, qd, qdd, tau, taud, &e);
    expect_err("qd row 5 -inf", rc, &e, JDT_E_ARGUMENT, "qd[5][2]", "-inf", NULL);
    qd[3 * 5 + 2] = 0.0;
    qdd[3 * 5 + 0] = NAN;
    err_reset(&e);
    rc = jdt_dynamics(&p.robot, N, q, qd, qdd, tau, taud, &e);
    expect_err("qdd row 5 NaN", rc, &e, JDT_E_ARGUMENT, "qdd[5][0]", "nan", NULL);
    /* a NaN beyond n rows is not read */
    qdd[3 * 5 + 0] = 0.0;
    q[3 * 7] = NAN;
    err_reset(&e);
    expect_ok("NaN beyond n", jdt_dynamics(&p.robot, 7, q, qd, qdd, tau, taud, &e),
              &e);
}
END_TEST

START_TEST(ik_bad)
{
    jdt_problem p;
    jdt_error e;
    double q[3], far[2] = {5.0, 0.0}, nan_tip[2] = {NAN, 0.0};
    int rc;
    paper(&p);
    err_reset(&e);
    rc = jdt_ik(&p.robot, far, 0.5, 1, q, &e);
    expect_err("ik unreachable", rc, &e, JDT_E_INFEASIBLE, "tip (5, 0)", "0.5",
               NULL);
    err_reset(&e);
    rc = jdt_ik(&p.robot, p.path.start, 0.5, 2, q, &e);
    expect_err("ik elbow 2", rc, &e, JDT_E_ELBOW, "elbow", "2", NULL);
    err_reset(&e);
    rc = jdt_ik(&p.robot, p.path.start, 0.5, 0, q, &e);
    expect_err("ik elbow 0", rc, &e, JDT_E_ELBOW, "elbow = 0", NULL, NULL);
    err_reset(&e);
    rc = jdt_ik(&p.robot, nan_tip, 0.5, 1, q, &e);
    expect_err("ik tip NaN", rc, &e, JDT_E_ARGUMENT, "tip", "nan", NULL);
    err_reset(&e);
    rc = jdt_ik(&p.robot, p.path.start, INFINITY, 1, q, &e);
    expect_err("ik theta3 inf", rc, &e, JDT_E_ARGUMENT, "theta3", "inf", NULL);
}
END_TEST

START_TEST(path_eval_bad)
{
    jdt_problem p;
    jdt_error e;
    double x[2];
    int rc;
    paper(&p);
    err_reset(&e);
    rc = jdt_path_eval(&p.path, NAN, x, NULL, NULL, &e);
    expect_err("path_eval t NaN", rc, &e, JDT_E_ARGUMENT, "t", "nan", NULL);
    p.path.duration = -1.0;
    err_reset(&e);
    rc = jdt_path_eval(&p.path, 0.0, x, NULL, NULL, &e);
    expect_err("path_eval duration -1", rc, &e, JDT_E_DURATION, "path.duration",
               "-1", NULL);
    paper(&p);
    p.path.profile = 7;
    err_reset(&e);
    rc = jdt_path_eval(&p.path, 0.0, x, NULL, NULL, &e);
    expect_err("path_eval profile 7", rc, &e, JDT_E_PROFILE, "path.profile", "7",
               NULL);
    paper(&p);
    p.path.end[1] = NAN;
    err_reset(&e);
    rc = jdt_path_eval(&p.path, 0.0, x, NULL, NULL, &e);
    expect_err("path_eval end[1] NaN", rc, &e, JDT_E_POINT, "path.end[1]", "nan",
               NULL);
}
END_TEST

START_TEST(resolve_bad)
{
    jdt_problem p;
    jdt_error e;
    jdt_resolved r;
    int rc;
    paper(&p);
    err_reset(&e);
    rc = jdt_resolve(&p, NAN, 0.5, 0.0, &r, &e);
    expect_err("resolve t NaN", rc, &e, JDT_E_ARGUMENT, "t = nan", NULL, NULL);
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, INFINITY, 0.0, &r, &e);
    expect_err("resolve theta3 inf", rc, &e, JDT_E_ARGUMENT, "theta3 = inf", NULL,
               NULL);
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, NAN, &r, &e);
    expect_err("resolve dtheta3 NaN", rc, &e, JDT_E_ARGUMENT, "dtheta3 = nan",
               NULL, NULL);
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 3.0, 0.0, &r, &e); /* no IK at t = 0 */
    expect_err("resolve no IK", rc, &e, JDT_E_INFEASIBLE, "theta3 = 3", NULL,
               NULL);
    p.elbow = 0;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, 0.0, &r, &e);
    expect_err("resolve elbow 0", rc, &e, JDT_E_ELBOW, "elbow = 0", NULL, NULL);
    paper(&p);
    p.robot.length[0] = 0.0;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, 0.0, &r, &e);
    expect_err("resolve length[0] = 0", rc, &e, JDT_E_LENGTH, "robot.length[0]",
               "0", NULL);
    paper(&p);
    p.path.duration = NAN;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, 0.0, &r, &e);
    expect_err("resolve duration NaN", rc, &e, JDT_E_DURATION, "path.duration",
               "nan", NULL);
    paper(&p);
    p.a1_min = -1.0;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, 0.0, &r, &e);
    expect_err("resolve a1_min -1", rc, &e, JDT_E_THRESHOLD, "a1_min", "-1", NULL);
    paper(&p);
    p.sing_min = 0.0;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, 0.5, 0.0, &r, &e);
    expect_err("resolve sing_min 0", rc, &e, JDT_E_THRESHOLD, "sing_min", "0",
               NULL);
    /* jdt.h: jdt_resolve reports "any jdt_problem_validate() error of the
     * ... thresholds"; validate refuses sing_min >= 1 with JDT_E_THRESHOLD */
    paper(&p);
    p.sing_min = 1.5;
    err_reset(&e);
    rc = jdt_resolve(&p, 0.0, p.start_theta3, 0.0, &r, &e);
    expect_err("resolve sing_min 1.5", rc, &e, JDT_E_THRESHOLD, "sing_min", "1.5",
               NULL);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* jdt_solve failures                                                        */
/* ------------------------------------------------------------------------ */

START_TEST(solve_bad_output_path)
{
    jdt_problem p;
    jdt_error e;
    char dir[4200], path[4400];
    int rc;
    small(&p);
    /* a directory that does not exist */
    tmp_path(path, sizeof path, "no-such-dir/x.jdtp");
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, NULL, &e);
    expect_err("missing directory", rc, &e, JDT_E_CREATE, path, NULL, NULL);
    ck_assert(!file_exists(path));
    /* a path that is an existing directory, with and without a slash */
    tmp_subdir(dir, sizeof dir, "out-is-dir");
    err_reset(&e);
    rc = jdt_solve(&p, dir, NULL, NULL, &e);
    expect_err("path is a directory", rc, &e, JDT_E_CREATE, dir, NULL, NULL);
    expect_dir_holds_only("path is a directory", dir, NULL);
    snprintf(path, sizeof path, "%s/", dir);
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, NULL, &e);
    expect_err("path ends in a slash", rc, &e, JDT_E_CREATE, path, NULL, NULL);
    expect_dir_holds_only("path ends in a slash", dir, NULL);
    ck_assert_int_eq(rmdir(dir), 0);
    /* the parent holds nothing from the failed solves (no temporary) */
    expect_dir_holds_only("tmpdir after failed solves", tmpdir, NULL);
    /* a regular file used as a directory */
    tmp_path(path, sizeof path, "plain-file");
    write_file(path, "x", 1);
    tmp_path(path, sizeof path, "plain-file/x.jdtp");
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, NULL, &e);
    expect_err("file as a directory", rc, &e, JDT_E_CREATE, path, NULL, NULL);
    tmp_path(path, sizeof path, "plain-file");
    ck_assert_int_eq(unlink(path), 0);
    /* the empty path */
    err_reset(&e);
    rc = jdt_solve(&p, "", NULL, NULL, &e);
    expect_err("empty path", rc, &e, JDT_E_CREATE, "empty", NULL, NULL);
}
END_TEST

START_TEST(solve_bad_threads)
{
    jdt_problem p;
    jdt_solve_options o;
    jdt_error e;
    char path[4200];
    int rc;
    small(&p);
    tmp_path(path, sizeof path, "threads.jdtp");
    jdt_solve_options_init(&o);
    ck_assert_int_eq(o.threads, 0);
    ck_assert(o.progress == NULL);
    ck_assert_ptr_eq(o.userdata, NULL);
    o.threads = -1;
    err_reset(&e);
    rc = jdt_solve(&p, path, &o, NULL, &e);
    expect_err("threads -1", rc, &e, JDT_E_THREADS, "threads", "-1", NULL);
    ck_assert(!file_exists(path));
    o.threads = INT32_MIN;
    err_reset(&e);
    rc = jdt_solve(&p, path, &o, NULL, &e);
    expect_err("threads INT_MIN", rc, &e, JDT_E_THREADS, "threads", "-2147483648",
               NULL);
    ck_assert(!file_exists(path));
    expect_dir_holds_only("after bad threads", tmpdir, NULL);
}
END_TEST

typedef struct cancel_state {
    int calls;
    int32_t last_done, total;
} cancel_state;

static int cancel_after_2(void *ud, int32_t done, int32_t total)
{
    cancel_state *s = (cancel_state *)ud;
    s->calls++;
    s->last_done = done;
    s->total = total;
    return done >= 2;
}

START_TEST(solve_cancelled)
{
    jdt_problem p;
    jdt_solve_options o;
    jdt_error e;
    cancel_state cs = {0, 0, 0};
    char dir[4200], path[4400];
    double cost = 42.0;
    int rc;
    small(&p);
    tmp_subdir(dir, sizeof dir, "cancel");
    snprintf(path, sizeof path, "%s/c.jdtp", dir);
    jdt_solve_options_init(&o);
    o.progress = cancel_after_2;
    o.userdata = &cs;
    err_reset(&e);
    rc = jdt_solve(&p, path, &o, &cost, &e);
    expect_err("cancelled", rc, &e, JDT_E_CANCELLED, "2", NULL, NULL);
    ck_assert_int_eq(cs.calls, 2);
    ck_assert_int_eq(cs.last_done, 2);
    ck_assert_int_eq(cs.total, p.grid.stages);
    ck_assert_msg(cost == 42.0, "cost0 written on cancel");
    ck_assert_msg(!file_exists(path), "a file exists at the output path");
    expect_dir_holds_only("after cancel", dir, NULL);
    expect_no_policy("after cancel", path);
}
END_TEST

/* A good policy at the path survives a cancelled solve, a solve without
 * solution and a solve that fails in the DP, byte for byte. */
START_TEST(solve_failure_keeps_old_file)
{
    jdt_problem p;
    jdt_solve_options o;
    jdt_error e;
    jdt_policy *pol;
    cancel_state cs = {0, 0, 0};
    char dir[4200], path[4400];
    unsigned char *before, *after;
    size_t nb, na;
    int rc, round;
    tmp_subdir(dir, sizeof dir, "keep");
    snprintf(path, sizeof path, "%s/k.jdtp", dir);
    small(&p);
    solve_ok(&p, path);
    before = read_file(path, &nb);
    for (round = 0; round < 3; round++) {
        small(&p);
        jdt_solve_options_init(&o);
        err_reset(&e);
        if (round == 0) {
            o.progress = cancel_after_2;
            o.userdata = &cs;
            rc = jdt_solve(&p, path, &o, NULL, &e);
            expect_err("cancel over a good file", rc, &e, JDT_E_CANCELLED, NULL,
                       NULL, NULL);
        } else if (round == 1) {
            p.grid.tau3.min = -0.01;
            p.grid.tau3.max = 0.01;
            p.grid.tau3.n = 2;
            rc = jdt_solve(&p, path, &o, NULL, &e);
            expect_err("no solution over a good file", rc, &e, JDT_E_NO_SOLUTION,
                       NULL, NULL, NULL);
        } else {
            /* the grid's theta3 band cannot reach the end point: the DP
             * finds no feasible node at the last stage */
            p.grid.theta3.min = 0.4;
            p.grid.theta3.max = 0.6;
            p.path.end[0] = 2.29;
            p.path.end[1] = 0.0;
            rc = jdt_solve(&p, path, &o, NULL, &e);
            expect_err("DP failure over a good file", rc, &e, JDT_E_UNREACHABLE,
                       "stage", NULL, NULL);
        }
        after = read_file(path, &na);
        ck_assert_msg(na == nb && memcmp(before, after, nb) == 0,
                      "round %d: the old policy changed", round);
        free(after);
        expect_dir_holds_only("after a failed solve over a good file", dir,
                              "k.jdtp");
        err_reset(&e);
        rc = jdt_policy_open(path, &pol, &e);
        expect_ok("old policy still opens", rc, &e);
        err_reset(&e);
        expect_ok("old policy verifies", jdt_policy_verify(pol, &e), &e);
        jdt_policy_close(pol);
    }
    free(before);
}
END_TEST

/* A full disk (RLIMIT_FSIZE, in a child) fails up front with
 * JDT_E_NOSPACE naming the file and leaves nothing; an unwritable
 * directory fails with JDT_E_CREATE. */
START_TEST(solve_disk_full_and_unwritable)
{
    jdt_problem p;
    char dir[4200], path[4400];
    jdt_error e;
    pid_t pid;
    int st, rc;
    tmp_subdir(dir, sizeof dir, "full");
    snprintf(path, sizeof path, "%s/f.jdtp", dir);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        struct rlimit rl;
        rl.rlim_cur = rl.rlim_max = 8192; /* the policy needs more */
        signal(SIGXFSZ, SIG_IGN);              /* EFBIG, not a signal */
        if (setrlimit(RLIMIT_FSIZE, &rl))
            _exit(10);
        jdt_solve_options o;
        jdt_solve_options_init(&o);
        o.threads = 1; /* an OpenMP pool does not survive fork() */
        small(&p);
        err_reset(&e);
        rc = jdt_solve(&p, path, &o, NULL, &e);
        if (rc != JDT_E_NOSPACE) {
            fprintf(stderr, "disk-full solve: %d %s\n", rc, e.message);
            _exit(11);
        }
        if (!strstr(e.message, "f.jdtp") || !strstr(e.message, "reserve"))
            _exit(12);
        _exit(0);
    }
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert_msg(WIFEXITED(st) && WEXITSTATUS(st) == 0,
                  "disk-full child: status %d (11: wrong code, 12: message)",
                  WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    expect_dir_holds_only("after a disk-full solve", dir, NULL);

    small(&p);
    err_reset(&e);
    rc = jdt_solve(&p, "/proc/jdt-no-write/x.jdtp", NULL, NULL, &e);
    expect_err("solve into /proc", rc, &e, JDT_E_CREATE, "/proc/jdt-no-write",
               NULL, NULL);
    if (geteuid() != 0) { /* root writes anywhere */
        ck_assert_int_eq(chmod(dir, 0555), 0);
        err_reset(&e);
        rc = jdt_solve(&p, path, NULL, NULL, &e);
        expect_err("solve into a read-only directory", rc, &e, JDT_E_CREATE,
                   "f.jdtp", NULL, NULL);
        ck_assert_int_eq(chmod(dir, 0755), 0);
    }
}
END_TEST

/* A policy truncated while open gives JDT_E_FILE_SIZE from every reader,
 * not SIGBUS; one removed while open still reads (the mapping holds it). */
START_TEST(policy_truncated_or_removed_while_open)
{
    jdt_problem p;
    jdt_policy *pol;
    jdt_error e;
    jdt_trace_row rows[64];
    jdt_trace_summary sum;
    char dir[4200], path[4400];
    struct stat stt;
    double c;
    tmp_subdir(dir, sizeof dir, "trunc");
    snprintf(path, sizeof path, "%s/t.jdtp", dir);
    small(&p);
    solve_ok(&p, path);
    ck_assert_int_le(p.grid.stages, 64);
    ck_assert_int_eq(jdt_policy_open(path, &pol, NULL), JDT_OK);
    ck_assert_int_eq(stat(path, &stt), 0);
    ck_assert_int_eq(truncate(path, stt.st_size / 2), 0);
    err_reset(&e);
    expect_err("trace of a truncated policy",
               jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 64, &sum, &e),
               &e, JDT_E_FILE_SIZE, "shrank", NULL, NULL);
    err_reset(&e);
    expect_err("verify of a truncated policy", jdt_policy_verify(pol, &e), &e,
               JDT_E_FILE_SIZE, "truncated", NULL, NULL);
    err_reset(&e);
    expect_err("cost0 of a truncated policy",
               jdt_policy_cost0(pol, p.start_theta3, 0.0, &c, &e), &e,
               JDT_E_FILE_SIZE, NULL, NULL, NULL);
    jdt_policy_close(pol);
    unlink(path);

    solve_ok(&p, path);
    ck_assert_int_eq(jdt_policy_open(path, &pol, NULL), JDT_OK);
    ck_assert_int_eq(unlink(path), 0);
    err_reset(&e);
    expect_ok("verify of a removed policy", jdt_policy_verify(pol, &e), &e);
    err_reset(&e);
    expect_ok("trace of a removed policy",
              jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 64, &sum, &e),
              &e);
    jdt_policy_close(pol);
}
END_TEST

START_TEST(solve_no_solution)
{
    jdt_problem p;
    jdt_error e;
    char dir[4200], path[4400], v[64];
    double cost = 42.0;
    int rc;
    tmp_subdir(dir, sizeof dir, "nosol");
    snprintf(path, sizeof path, "%s/n.jdtp", dir);
    small(&p);
    p.grid.theta3.n = 21;
    p.grid.dtheta3.n = 11;
    p.grid.stages = 6;
    p.grid.tau3.min = -0.01;
    p.grid.tau3.max = 0.01;
    p.grid.tau3.n = 2;
    err_reset(&e);
    expect_ok("tight tau3 problem validates", jdt_problem_validate(&p, &e), &e);
    fmt_g(v, sizeof v, p.start_theta3);
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, &cost, &e);
    expect_err("no admissible motion", rc, &e, JDT_E_NO_SOLUTION, "start", v, NULL);
    ck_assert_msg(cost == 42.0, "cost0 written without a solution");
    ck_assert_msg(!file_exists(path), "jdt_solve left a file");
    expect_dir_holds_only("after no solution", dir, NULL);
    expect_no_policy("after no solution", path);
}
END_TEST

START_TEST(solve_fails_in_dp)
{
    jdt_problem p;
    jdt_error e;
    char dir[4200], path[4400];
    int rc;
    tmp_subdir(dir, sizeof dir, "dpfail");
    snprintf(path, sizeof path, "%s/u.jdtp", dir);
    small(&p);
    p.grid.theta3.min = 0.4;
    p.grid.theta3.max = 0.6;
    p.path.end[0] = 2.29;
    p.path.end[1] = 0.0;
    err_reset(&e);
    expect_ok("band problem validates", jdt_problem_validate(&p, &e), &e);
    err_reset(&e);
    rc = jdt_solve(&p, path, NULL, NULL, &e);
    expect_err("DP finds no feasible node", rc, &e, JDT_E_UNREACHABLE, "stage",
               NULL, NULL);
    ck_assert_msg(!file_exists(path), "jdt_solve left a file");
    expect_dir_holds_only("after a DP failure", dir, NULL);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* jdt_policy_open / verify on bad files                                     */
/* ------------------------------------------------------------------------ */

START_TEST(open_missing_and_foreign)
{
    jdt_policy *pol;
    jdt_error e;
    char path[4200], dir[4200];
    unsigned char big[5000];
    int rc;
    tmp_path(path, sizeof path, "missing.jdtp");
    pol = (jdt_policy *)(uintptr_t)1;
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    expect_err("missing file", rc, &e, JDT_E_OPEN, path, NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);

    tmp_path(path, sizeof path, "foreign.txt");
    write_file(path, "this is not a policy\n", 21);
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    expect_err("text file", rc, &e, JDT_E_NOT_POLICY, path, NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);

    /* a text file longer than a header: bad magic */
    memset(big, 'a', sizeof big);
    tmp_path(path, sizeof path, "foreign-big.txt");
    write_file(path, big, sizeof big);
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    expect_err("long text file", rc, &e, JDT_E_NOT_POLICY, "magic", NULL, NULL);

    tmp_path(path, sizeof path, "empty.jdtp");
    write_file(path, "", 0);
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    expect_err("empty file", rc, &e, JDT_E_NOT_POLICY, path, NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);

    tmp_subdir(dir, sizeof dir, "a-directory");
    err_reset(&e);
    rc = jdt_policy_open(dir, &pol, &e);
    expect_err("directory", rc, &e, JDT_E_OPEN, dir, NULL, NULL);
    ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

START_TEST(open_corrupted)
{
    jdt_policy *pol;
    jdt_error e;
    char path[4200], good[4200], v[64];
    unsigned char *buf, *b;
    size_t len;
    uint16_t u16;
    int32_t i32;
    int rc;

    buf = good_policy("good.jdtp", good, sizeof good, &len);
    ck_assert_uint_gt(len, HDR);
    ck_assert_uint_eq(hdr_crc(buf), my_crc32c(buf, HDR_CRC_AT));
    err_reset(&e);
    rc = jdt_policy_open(good, &pol, &e);
    expect_ok("good policy opens", rc, &e);
    expect_ok("good policy verifies", jdt_policy_verify(pol, &e), &e);
    jdt_policy_close(pol);
    b = malloc(len + 4096);
    ck_assert(b != NULL);

    /* header checksum byte flipped */
    memcpy(b, buf, len);
    b[HDR_CRC_AT] ^= 0xFF;
    rc = open_variant("hcrc.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("header CRC byte flipped", rc, &e, JDT_E_HEADER_CRC, "checksum",
               NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);
    /* a header field flipped without fixing the CRC */
    memcpy(b, buf, len);
    b[100] ^= 0x01;
    rc = open_variant("hfield.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("header byte flipped", rc, &e, JDT_E_HEADER_CRC, "checksum", NULL,
               NULL);

    /* bytes appended */
    memcpy(b, buf, len);
    b[len] = 0;
    rc = open_variant("append1.jdtp", b, len + 1, &pol, &e, path, sizeof path);
    snprintf(v, sizeof v, "%lu", (unsigned long)(len + 1));
    expect_err("1 byte appended", rc, &e, JDT_E_FILE_SIZE, v, NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);
    memset(b + len, 0, 4096);
    rc = open_variant("append4096.jdtp", b, len + 4096, &pol, &e, path,
                      sizeof path);
    expect_err("4096 bytes appended", rc, &e, JDT_E_FILE_SIZE, "bytes", NULL, NULL);
    /* truncated */
    rc = open_variant("trunc1.jdtp", buf, len - 1, &pol, &e, path, sizeof path);
    snprintf(v, sizeof v, "%lu", (unsigned long)(len - 1));
    expect_err("truncated by 1 byte", rc, &e, JDT_E_FILE_SIZE, v, NULL, NULL);
    rc = open_variant("trunc-hdr.jdtp", buf, HDR, &pol, &e, path, sizeof path);
    expect_err("truncated to the header", rc, &e, JDT_E_FILE_SIZE, "4096", NULL,
               NULL);
    rc = open_variant("trunc-short.jdtp", buf, 100, &pol, &e, path, sizeof path);
    expect_err("truncated inside the header", rc, &e, JDT_E_NOT_POLICY, "shorter",
               NULL, NULL);

    /* endianness probe byte-swapped (checked before the CRC) */
    memcpy(b, buf, len);
    {
        unsigned char t;
        t = b[12], b[12] = b[15], b[15] = t;
        t = b[13], b[13] = b[14], b[14] = t;
    }
    rc = open_variant("endian.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("probe swapped", rc, &e, JDT_E_ENDIAN, "probe", "0x04030201", NULL);
    ck_assert_ptr_eq(pol, NULL);
    hdr_fix_crc(b);
    rc = open_variant("endian-crc.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("probe swapped, CRC fixed", rc, &e, JDT_E_ENDIAN, "probe",
               "0x04030201", NULL);

    /* major version bumped (checked before the CRC) */
    memcpy(b, buf, len);
    memcpy(&u16, b + 8, 2);
    ck_assert_uint_eq(u16, 1);
    u16 = 2;
    memcpy(b + 8, &u16, 2);
    rc = open_variant("version.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("major version 2", rc, &e, JDT_E_VERSION, "major version = 2",
               NULL, NULL);
    ck_assert_ptr_eq(pol, NULL);
    hdr_fix_crc(b);
    rc = open_variant("version-crc.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("major version 2, CRC fixed", rc, &e, JDT_E_VERSION,
               "major version = 2", NULL, NULL);
    /* a minor version bump is accepted */
    memcpy(b, buf, len);
    u16 = 7;
    memcpy(b + 10, &u16, 2);
    hdr_fix_crc(b);
    rc = open_variant("minor.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_ok("minor version 7", rc, &e);
    jdt_policy_close(pol);

    /* bad magic */
    memcpy(b, buf, len);
    b[1] = 'X';
    rc = open_variant("magic.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("bad magic", rc, &e, JDT_E_NOT_POLICY, "magic", NULL, NULL);

    /* a header field out of range, CRC fixed: theta3.n = 1 at offset 24 */
    memcpy(b, buf, len);
    i32 = 1;
    memcpy(b + 24, &i32, 4);
    hdr_fix_crc(b);
    rc = open_variant("field.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("theta3.n = 1 in the header", rc, &e, JDT_E_HEADER_FIELD,
               "grid.theta3.n", NULL, NULL);
    /* element size 4 at offset 16 */
    memcpy(b, buf, len);
    u16 = 4;
    memcpy(b + 16, &u16, 2);
    hdr_fix_crc(b);
    rc = open_variant("esize.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("element size 4", rc, &e, JDT_E_HEADER_FIELD, "element sizes",
               NULL, NULL);
    /* an incomplete solve: completed stages (offset 232) = 0 */
    memcpy(b, buf, len);
    memcpy(&i32, b + 232, 4);
    ck_assert_int_eq(i32, 11);
    i32 = 0;
    memcpy(b + 232, &i32, 4);
    hdr_fix_crc(b);
    rc = open_variant("incomplete.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_err("0 of 11 stages", rc, &e, JDT_E_INCOMPLETE, "0 of 11", NULL, NULL);

    /* flipped payload bytes: opens, verify fails */
    memcpy(b, buf, len);
    b[HDR + 3] ^= 0x5A;
    rc = open_variant("payload.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_ok("payload flipped opens", rc, &e);
    err_reset(&e);
    rc = jdt_policy_verify(pol, &e);
    expect_err("payload flipped", rc, &e, JDT_E_SLAB_CRC, "stage 0", NULL, NULL);
    jdt_policy_close(pol);
    memcpy(b, buf, len);
    b[HDR + 10 * 21 * 11 * 2 + 5] ^= 0x01; /* stage 10 */
    rc = open_variant("payload-last.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_ok("last slab flipped opens", rc, &e);
    err_reset(&e);
    rc = jdt_policy_verify(pol, &e);
    expect_err("last slab flipped", rc, &e, JDT_E_SLAB_CRC, "stage 10", NULL, NULL);
    jdt_policy_close(pol);
    memcpy(b, buf, len);
    b[len - 1] ^= 0x01; /* the stage CRC table */
    rc = open_variant("crctab.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_ok("CRC table flipped opens", rc, &e);
    err_reset(&e);
    rc = jdt_policy_verify(pol, &e);
    expect_err("CRC table flipped", rc, &e, JDT_E_SLAB_CRC, "checksum", NULL, NULL);
    jdt_policy_close(pol);
    memcpy(b, buf, len);
    b[len - 4 * 11 - 3] ^= 0x10; /* the stage-0 cost table */
    rc = open_variant("cost0.jdtp", b, len, &pol, &e, path, sizeof path);
    expect_ok("cost table flipped opens", rc, &e);
    err_reset(&e);
    rc = jdt_policy_verify(pol, &e);
    expect_err("cost table flipped", rc, &e, JDT_E_SLAB_CRC, "cost", NULL, NULL);
    jdt_policy_close(pol);

    free(b);
    free(buf);
}
END_TEST

/* ------------------------------------------------------------------------ */
/* jdt_trace / jdt_policy_cost0                                              */
/* ------------------------------------------------------------------------ */

START_TEST(trace_bad)
{
    jdt_policy *pol;
    jdt_problem p;
    jdt_error e;
    jdt_trace_row rows[11];
    jdt_trace_summary s;
    char path[4200], v[64];
    double cost;
    size_t len;
    int rc, th_bad_found = 0;
    double th_bad = NAN;
    int i;

    free(good_policy("trace.jdtp", path, sizeof path, &len));
    err_reset(&e);
    rc = jdt_policy_open(path, &pol, &e);
    expect_ok("open", rc, &e);
    err_reset(&e);
    expect_ok("problem", jdt_policy_problem(pol, &p, &e), &e);
    ck_assert_uint_eq(jdt_policy_stages(pol), 11);
    err_reset(&e);
    expect_ok("trace", jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 11,
                                 &s, &e),
              &e);

    /* start outside the grid on each side */
    {
        const double st[4][2] = {{-2.0, 0.0}, {2.0, 0.0}, {0.5, -3.5}, {0.5, 3.5}};
        for (i = 0; i < 4; i++) {
            fmt_g(v, sizeof v, st[i][0] == 0.5 ? st[i][1] : st[i][0]);
            err_reset(&e);
            rc = jdt_trace(pol, st[i][0], st[i][1], rows, 11, &s, &e);
            expect_err("trace start outside", rc, &e, JDT_E_START_OUTSIDE,
                       "(theta3, dtheta3)", v, NULL);
            err_reset(&e);
            rc = jdt_policy_cost0(pol, st[i][0], st[i][1], &cost, &e);
            expect_err("cost0 outside", rc, &e, JDT_E_START_OUTSIDE,
                       "(theta3, dtheta3)", v, NULL);
        }
    }
    err_reset(&e);
    rc = jdt_trace(pol, NAN, 0.0, rows, 11, &s, &e);
    expect_err("trace start NaN", rc, &e, JDT_E_ARGUMENT, "theta3", "nan", NULL);
    err_reset(&e);
    rc = jdt_policy_cost0(pol, 0.5, INFINITY, &cost, &e);
    expect_err("cost0 dtheta3 inf", rc, &e, JDT_E_ARGUMENT, "dtheta3", "inf", NULL);

    /* too few rows */
    err_reset(&e);
    rc = jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 10, &s, &e);
    expect_err("nrows 10 < 11", rc, &e, JDT_E_ARGUMENT, "nrows = 10", "11", NULL);
    err_reset(&e);
    rc = jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows, 0, &s, &e);
    expect_err("nrows 0", rc, &e, JDT_E_ARGUMENT, "nrows = 0", NULL, NULL);

    /* a start inside the grid where the IK fails */
    for (i = 0; i <= 100 && !th_bad_found; i++) {
        jdt_resolved r;
        const double t3 = p.grid.theta3.min +
                          (p.grid.theta3.max - p.grid.theta3.min) * i / 100.0;
        if (jdt_resolve(&p, 0.0, t3, 0.0, &r, NULL) == JDT_E_INFEASIBLE) {
            th_bad = t3;
            th_bad_found = 1;
        }
    }
    ck_assert(th_bad_found);
    fmt_g(v, sizeof v, th_bad);
    err_reset(&e);
    rc = jdt_trace(pol, th_bad, 0.0, rows, 11, &s, &e);
    expect_err("trace infeasible start", rc, &e, JDT_E_START_INFEASIBLE, "stage 0",
               v, NULL);
    jdt_policy_close(pol);
}
END_TEST

/* ------------------------------------------------------------------------ */

/* Remove everything inside dir (not dir itself). */
static void rm_contents(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *de;
    char sub[8192];
    if (!d)
        return;
    while ((de = readdir(d)) != NULL) {
        struct stat st;
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        snprintf(sub, sizeof sub, "%s/%s", dir, de->d_name);
        if (lstat(sub, &st) == 0 && S_ISDIR(st.st_mode)) {
            rm_contents(sub);
            rmdir(sub);
        } else {
            unlink(sub);
        }
    }
    closedir(d);
}

static void rm_tree(const char *dir)
{
    rm_contents(dir);
    rmdir(dir);
}

/* Remove everything left in tmpdir between tests that list it. */
static void clean_tmpdir(void) { rm_contents(tmpdir); }

static Suite *errors_suite(void)
{
    Suite *s = suite_create("errors");
    TCase *tc;

    tc = tcase_create("status");
    tcase_add_test(tc, status_table);
    tcase_add_test(tc, version_string);
    suite_add_tcase(s, tc);

    tc = tcase_create("validate");
    tcase_add_loop_test(tc, validate_field, 0, N_VCASES);
    tcase_add_test(tc, validate_control_count_limit);
    tcase_add_loop_test(tc, validate_grid_overflow, 0, N_OVERFLOW);
    tcase_add_test(tc, validate_start_infeasible);
    tcase_add_test(tc, validate_unreachable);
    suite_add_tcase(s, tc);

    tc = tcase_create("arguments");
    tcase_add_checked_fixture(tc, clean_tmpdir, NULL);
    tcase_add_test(tc, null_arguments);
    tcase_add_test(tc, preset_unknown);
    tcase_add_test(tc, robot_functions);
    tcase_add_test(tc, dynamics_nan_row);
    tcase_add_test(tc, ik_bad);
    tcase_add_test(tc, path_eval_bad);
    tcase_add_test(tc, resolve_bad);
    suite_add_tcase(s, tc);

    tc = tcase_create("solve");
    tcase_add_checked_fixture(tc, clean_tmpdir, NULL);
    tcase_add_loop_test(tc, solve_refuses_field, 0, N_VCASES);
    tcase_add_test(tc, solve_bad_output_path);
    tcase_add_test(tc, solve_bad_threads);
    tcase_add_test(tc, solve_cancelled);
    tcase_add_test(tc, solve_failure_keeps_old_file);
    tcase_add_test(tc, solve_no_solution);
    tcase_add_test(tc, solve_disk_full_and_unwritable);
    tcase_add_test(tc, solve_fails_in_dp);
    suite_add_tcase(s, tc);

    tc = tcase_create("policy");
    tcase_add_checked_fixture(tc, clean_tmpdir, NULL);
    tcase_add_test(tc, open_missing_and_foreign);
    tcase_add_test(tc, open_corrupted);
    tcase_add_test(tc, trace_bad);
    tcase_add_test(tc, policy_truncated_or_removed_while_open);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr;
    int failed;
    const char *base = getenv("TMPDIR");
    if (!base || !*base)
        base = "/tmp";
    snprintf(tmpdir, sizeof tmpdir, "%s/jdt-test-errors-XXXXXX", base);
    if (!mkdtemp(tmpdir)) {
        perror("mkdtemp");
        return 1;
    }
    sr = srunner_create(errors_suite());
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    rm_tree(tmpdir);
    return failed == 0 ? 0 : 1;
}
