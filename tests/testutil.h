/* testutil.h - what the Check test programs share: a fresh temporary
 * directory and running a suite to an exit status.  Needs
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
