/*
 * fuzz-policy.c - libFuzzer harness for the policy-file opener.
 *
 * Each input is written to a file and given to jdt_policy_open(); a file
 * that opens is also verified, its cost table read and a trace run from
 * its start, so every reader of the mapping is exercised.  Whatever the
 * bytes, none of it may read out of bounds, allocate without bound or
 * crash (ASan and UBSan watch); errors are fine.
 *
 * Built by tools/fuzz with clang -fsanitize=fuzzer; built without
 * JDT_LIBFUZZER it is a replay driver that runs the harness over files
 * given on the command line (tests/meson.build: the seed corpus and every
 * regression input, under the normal build).
 */
#define _POSIX_C_SOURCE 200809L
#include <jdt.h>

#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char path[256];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    jdt_policy *pol = NULL;
    jdt_error e;
    int fd;
    size_t off = 0;
    if (!path[0]) {
        const char *d = getenv("TMPDIR");
        snprintf(path, sizeof path, "%s/jdt-fuzz-policy.%ld", d && *d ? d : "/tmp",
                 (long)getpid());
    }
    fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return 0;
    while (off < size) {
        const ssize_t k = write(fd, data + off, size - off);
        if (k <= 0)
            break;
        off += (size_t)k;
    }
    close(fd);
    if (jdt_policy_open(path, &pol, &e) == JDT_OK) {
        jdt_problem p;
        const int16_t *ctrl;
        int32_t dims[3];
        size_t n;
        double c;
        (void)jdt_policy_verify(pol, &e);
        if (jdt_policy_problem(pol, &p, &e) == JDT_OK) {
            (void)jdt_policy_cost0(pol, p.start_theta3, p.start_dtheta3, &c, &e);
            n = jdt_policy_stages(pol);
            if (n > 0 && n <= 100000) {
                jdt_trace_row *rows = malloc(n * sizeof *rows);
                jdt_trace_summary s;
                if (rows) {
                    (void)jdt_trace(pol, p.start_theta3, p.start_dtheta3, rows,
                                    n, &s, &e);
                    free(rows);
                }
            }
            (void)jdt_policy_controls(pol, &ctrl, dims, &e);
        }
        jdt_policy_close(pol);
    }
    unlink(path);
    return 0;
}

#ifndef JDT_LIBFUZZER
#define REPLAY_NAME "fuzz-policy"
#include "replay.h"
#endif
