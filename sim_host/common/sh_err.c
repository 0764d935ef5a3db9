/* sh_err: formatting of located error messages. */
#include "common/sh_err.h"

#include <stdarg.h>
#include <stdio.h>

int sh_err_set(sh_err *err, const char *file, int line, const char *fmt, ...)
{
    if (!err)
        return -1;
    int n;
    if (line > 0)
        n = snprintf(err->msg, sizeof err->msg, "%s:%d: ", file, line);
    else
        n = snprintf(err->msg, sizeof err->msg, "%s: ", file);
    if (n < 0 || (size_t)n >= sizeof err->msg)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg + n, sizeof err->msg - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}
