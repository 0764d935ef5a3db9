/* sh_err: one error message carried out of any sim_host call.
 * Every message has the form "FILE:LINE: what is wrong (fix: what to do)" so
 * a user can go straight to the offending line. */
#ifndef SH_ERR_H
#define SH_ERR_H

#include <stddef.h>

typedef struct {
    char msg[768];
} sh_err;

/* Formats "file:line: what" into err; line <= 0 omits the line number.
 * Always returns -1 so callers can write `return sh_err_set(...)`. */
int sh_err_set(sh_err *err, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
