/* status.c - the status table, jdt_strerror() and per-call error reports. */
#include "internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *jdt_strerror(int code)
{
    switch (code) {
#define JDT__TEXT(name, value, text) \
    case value:                      \
        return text;
        JDT_STATUS_MAP(JDT__TEXT)
#undef JDT__TEXT
    default:
        return "unknown error";
    }
}

const char *jdt_status_name(int code)
{
    switch (code) {
#define JDT__NAME(name, value, text) \
    case value:                      \
        return "JDT_" #name;
        JDT_STATUS_MAP(JDT__NAME)
#undef JDT__NAME
    default:
        return NULL;
    }
}

const char *jdt_version(void)
{
#define JDT__STR2(x) #x
#define JDT__STR(x) JDT__STR2(x)
    return JDT__STR(JDT_VERSION_MAJOR) "." JDT__STR(JDT_VERSION_MINOR) "." JDT__STR(
        JDT_VERSION_PATCH);
}

int err_set(jdt_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        int n;
        err->code = code;
        va_start(ap, fmt);
        n = vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        if (n < 0)
            snprintf(err->message, sizeof err->message, "%s",
                     jdt_strerror(code));
    }
    return code;
}
