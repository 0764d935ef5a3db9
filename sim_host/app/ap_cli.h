/* ap_cli: what every mode of sim_host's command line shares: the usage,
 * glibc's getopt_long (--name VALUE and --name=VALUE) and one message per
 * mistake.
 *
 * A mistake prints "sim_host: what is wrong (fix: what to do)" and the usage
 * to stderr, and the mode exits 2; --help prints the usage and --version the
 * build's `git describe` to stdout, and the mode exits 0. */
#ifndef AP_CLI_H
#define AP_CLI_H

#include <stdio.h>

/* One long option of a mode.  `value` says what it takes, for the messages
 * ("an integer in [0, 2147483647]"; NULL: it takes none); `example` is a
 * good value, for their fixes. */
typedef struct {
    const char *name;
    int id;
    const char *value, *example;
} ap_cli_opt;

/* Stores one option in ctx: 0, -1 if the value is bad (the parser says so),
 * or the exit code after a message of its own. */
typedef int ap_cli_take(void *ctx, int id, const char *value);

/* ap_cli_parse went through; anything else it returns is the exit code. */
#define AP_CLI_GO (-1)

/* Parses argv[1..] against opts (ended by a NULL name) plus --help and
 * --version, handing each option to take (NULL: the options are mere
 * flags).  On AP_CLI_GO the operands are argv[optind..argc-1]; with
 * operands 0 there must be none. */
int ap_cli_parse(int argc, char **argv, const ap_cli_opt *opts, ap_cli_take *take, void *ctx,
                 int operands);

/* A mode that takes only files (--check, --check-fmu): parses it and
 * returns AP_CLI_GO with the files at argv[optind..], or the exit code
 * (also when no file is given: "--MODE needs at least one WHAT"). */
int ap_cli_files(int argc, char **argv, const char *mode, const char *what,
                 const char *example);

/* Prints "sim_host: MESSAGE" and the usage to stderr; returns 2. */
int ap_cli_bad(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

void ap_cli_usage(FILE *f);

/* A whole number in [lo, hi] / a finite number: 0, or -1 if s is none. */
int ap_cli_long(const char *s, long lo, long hi, long *out);
int ap_cli_double(const char *s, double *out);

#endif
