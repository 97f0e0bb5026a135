/*
 * fuzz-cli.c - libFuzzer harness for the tools' argument parsing.
 *
 * The first byte picks the tool (even: jdt-solve, odd: jdt-trace); the
 * rest is split at NUL and newline bytes into at most 48 arguments.  The
 * tools are compiled into this harness with main renamed, CLI_EXIT
 * returning here instead of exiting, and JDT_CLI_PARSE_ONLY, so each run
 * parses and validates but never solves or opens files.  No input may
 * crash, overflow or read out of bounds.
 *
 * Built without JDT_LIBFUZZER it replays files given on the command line.
 */
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

jmp_buf cli_fuzz_jmp;
#if defined(__GNUC__)
__attribute__((noreturn))
#endif
void cli_fuzz_exit(int code);
void cli_fuzz_exit(int code) { longjmp(cli_fuzz_jmp, code + 1); }

int jdt_solve_main(int argc, char **argv);
int jdt_trace_main(int argc, char **argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    enum { MAXARG = 48 };
    char *buf, *argv[MAXARG + 2];
    volatile int argc = 1;
    size_t i, start = 1;
    if (size < 1 || size > 4096)
        return 0;
    buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    argv[0] = (char *)(data[0] % 2 ? "jdt-trace" : "jdt-solve");
    for (i = 1; i <= size && argc < MAXARG + 1; i++) {
        if (i == size || buf[i] == '\0' || buf[i] == '\n') {
            buf[i] = '\0';
            argv[argc++] = buf + start;
            start = i + 1;
        }
    }
    argv[argc] = NULL;
    if (setjmp(cli_fuzz_jmp) == 0) {
        if (data[0] % 2)
            (void)jdt_trace_main(argc, argv);
        else
            (void)jdt_solve_main(argc, argv);
    }
    free(buf);
    return 0;
}

#ifndef JDT_LIBFUZZER
#define REPLAY_NAME "fuzz-cli"
#include "replay.h"
#endif
