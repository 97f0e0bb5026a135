/* cli.h - argument helpers shared by the command-line tools (public API
 * only).  Usage errors exit 2, library errors exit 1. */
#ifndef JDT_TOOLS_CLI_H
#define JDT_TOOLS_CLI_H

#include <jdt.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* How a usage error ends the process; the fuzz harness (tests/fuzz)
 * redefines it to return to the harness instead. */
#ifndef CLI_EXIT
#define CLI_EXIT(code) exit(code)
#endif

static const char *cli_prog = "jdt";

static inline void cli_usage_error(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "%s: ", cli_prog);
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\nTry '%s --help'.\n", cli_prog);
    CLI_EXIT(2);
}

static inline int cli_fail(int rc, const jdt_error *e)
{
    fprintf(stderr, "%s: error: %s (%s)\n", cli_prog, e->message,
            jdt_status_name(rc) ? jdt_status_name(rc) : "?");
    return 1;
}

/* A finite double, the whole string. */
static inline double cli_double(const char *flag, const char *s)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    /* an underflow (ERANGE with a tiny result) is a valid tiny number */
    if (end == s || *end != '\0' || !isfinite(v) ||
        (errno == ERANGE && fabs(v) > 1.0))
        cli_usage_error("%s = \"%s\": not a finite number", flag, s);
    return v;
}

static inline long cli_long(const char *flag, const char *s)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < INT32_MIN ||
        v > INT32_MAX)
        cli_usage_error("%s = \"%s\": not a 32-bit integer", flag, s);
    return v;
}

/* "a,b[,c]": exactly n finite numbers. */
static inline void cli_vec(const char *flag, const char *s, double *out, int n)
{
    char buf[256];
    char *tok, *save = buf;
    int i = 0;
    if (strlen(s) >= sizeof buf)
        cli_usage_error("%s = \"%s\": too long", flag, s);
    strcpy(buf, s);
    while ((tok = save) != NULL) {
        char *comma = strchr(tok, ',');
        if (comma) {
            *comma = '\0';
            save = comma + 1;
        } else {
            save = NULL;
        }
        if (i >= n)
            cli_usage_error("%s = \"%s\": too many values", flag, s);
        {
            char *end;
            errno = 0;
            out[i] = strtod(tok, &end);
            if (end == tok || *end != '\0' || !isfinite(out[i]) ||
                (errno == ERANGE && fabs(out[i]) > 1.0))
                cli_usage_error("%s = \"%s\": each value must be a finite "
                                "number",
                                flag, s);
            i++;
        }
    }
    if (i != n)
        cli_usage_error("%s = \"%s\": too few values", flag, s);
}

/* The value of option argv[*i] (advancing *i), or exit. */
static inline const char *cli_value(int argc, char **argv, int *i)
{
    if (*i + 1 >= argc)
        cli_usage_error("option %s needs a value%s", argv[*i], "");
    return argv[++*i];
}

/* A JSON string literal. */
static inline void cli_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

/* A JSON number (null if not finite). */
static inline void cli_json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}

#endif
