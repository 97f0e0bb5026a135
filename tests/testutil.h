/* testutil.h - what the Check test programs share: a fresh temporary
 * directory, reading a file whole, and running a suite to an exit status.  Needs
 * _POSIX_C_SOURCE >= 200809L (mkdtemp) defined before the first include. */
#ifndef JDT_TESTUTIL_H
#define JDT_TESTUTIL_H

#include <check.h>
#include <stdio.h>
#include <stdlib.h>

/* "$TMPDIR/jdt-test-NAME-XXXXXX" made into buf; exits 99 (hard error)
 * if it cannot be made. */
static inline void test_tmpdir(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/jdt-test-%s-XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", name);
    if (!mkdtemp(buf)) {
        perror("mkdtemp");
        exit(99);
    }
}

/* The whole of a file into a malloc'd *buf of *len bytes; 0 on success. */
static inline int test_read_file(const char *path, unsigned char **buf,
                                 long *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    *len = ftell(f);
    fseek(f, 0, SEEK_SET);
    *buf = (unsigned char *)malloc((size_t)*len + 1);
    if (!*buf || fread(*buf, 1, (size_t)*len, f) != (size_t)*len) {
        fclose(f);
        return -1;
    }
    fclose(f);
    return 0;
}

/* Run every test of s; EXIT_SUCCESS if none failed. */
static inline int test_run(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

#endif
