/* ap_cli: the usage, option parsing and messages of the command line. */
#include "app/ap_cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_version.h"

void ap_cli_usage(FILE *f)
{
    fputs("usage: sim_host --experiment E.yaml [--robot R.yaml] [--fmu F.fmu] [--seed N]\n"
          "                [--iterations N | --duration S] [--poses-every S] [--out DIR [--overwrite]]\n"
          "                [--quiet] [--fmu-timeout S]\n"
          "       sim_host --replay DIR/run.lcmlog [--fmu F.fmu] [--experiment E.yaml]\n"
          "                [--set NAME=VALUE]... [--fmu-timeout S]\n"
          "       sim_host --check-fmu F.fmu...\n"
          "       sim_host --resolve E.yaml [--robot R.yaml]   (the experiment as run, JSON)\n"
          "       sim_host --check ROBOT.yaml...\n"
          "       sim_host --physics-only --robot R.yaml --gait G.yaml --duration S\n"
          "                [--profile P] [--seed N] [--trace OUT.csv]\n"
          "       sim_host --dump-geometry R.yaml [--settled] [--profile P]\n"
          "       sim_host --bench-step R.yaml [--steps N] [--profile P]\n"
          "       sim_host --help | --version\n"
          "A mode's option comes first; --name VALUE can also be written --name=VALUE.\n"
          "In the last three modes --iterations N overrides the profile's quickstep iterations.\n",
          f);
}

int ap_cli_bad(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("sim_host: ", stderr);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    ap_cli_usage(stderr);
    return 2;
}

/* One mode's options; getopt_long's val of opts[i] is i + 1, then come
 * --help (n + 1) and --version (n + 2). */
typedef struct {
    const ap_cli_opt *opts;
    int n;
    ap_cli_take *take;
    void *ctx;
} parser;

/* The options that begin with the first n letters of name, into buf as
 * "--a, --b"; returns how many. */
static int matches(const struct option *lo, const char *name, size_t n, char *buf, size_t size)
{
    int count = 0;
    buf[0] = 0;
    for (const struct option *o = lo; o->name; o++)
        if (strncmp(o->name, name, n) == 0) {
            size_t used = strlen(buf);
            snprintf(buf + used, size - used, "%s--%s", count++ ? ", " : "", o->name);
        }
    return count;
}

/* A word getopt_long refused: a flag given a value (optopt its val), an
 * unknown or ambiguous (abbreviated) long option (optopt 0), a short option
 * (sim_host has none). */
static int refused(const parser *p, const struct option *lo, const char *word)
{
    if (optopt > 0 && optopt <= p->n + 2)
        return ap_cli_bad("--%s takes no value (fix: write just --%s)", lo[optopt - 1].name,
                          lo[optopt - 1].name);
    if (optopt)
        return ap_cli_bad("unknown option -%c (fix: sim_host's options are long, e.g. --help)",
                          optopt);
    int len = (int)strcspn(word, "=");
    char names[256];
    if (len > 2 && matches(lo, word + 2, (size_t)len - 2, names, sizeof names) > 1)
        return ap_cli_bad("ambiguous option %.*s (fix: write out one of %s)", len, word, names);
    return ap_cli_bad("unknown option %.*s (fix: see the usage below)", len, word);
}

static int missing(const ap_cli_opt *o)
{
    return ap_cli_bad("--%s needs %s (fix: e.g. --%s %s)", o->name, o->value, o->name,
                      o->example);
}

static int help_or_version(int help)
{
    if (help)
        ap_cli_usage(stdout);
    else
        printf("sim_host %s\n", sh_version());
    return 0;
}

/* One answer of getopt_long: AP_CLI_GO, or the exit code.  getopt_long
 * takes the next word as an option's value even when it is an option: a
 * value spelled like one is a missing value, except --help and --version,
 * which are honoured ("sim_host --dump-geometry --help" asks for help). */
static int answer(const parser *p, const struct option *lo, int c, char **argv)
{
    if (c == '?')
        return refused(p, lo, argv[optind - 1]);
    if (c == ':')
        return missing(&p->opts[optopt - 1]);
    if (c > p->n)
        return help_or_version(c == p->n + 1);
    const ap_cli_opt *o = &p->opts[c - 1];
    if (optarg && strncmp(optarg, "--", 2) == 0 && optarg == argv[optind - 1]) {
        if (!strcmp(optarg, "--help") || !strcmp(optarg, "--version"))
            return help_or_version(optarg[2] == 'h');
        return missing(o);
    }
    int rc = p->take ? p->take(p->ctx, o->id, optarg) : 0;
    if (rc < 0)
        return ap_cli_bad("--%s %s: expected %s (fix: e.g. --%s %s)", o->name, optarg, o->value,
                          o->name, o->example);
    return rc ? rc : AP_CLI_GO;
}

static void long_options(const parser *p, struct option *lo)
{
    for (int i = 0; i < p->n; i++)
        lo[i] = (struct option){p->opts[i].name, p->opts[i].value ? required_argument : no_argument,
                                NULL, i + 1};
    lo[p->n] = (struct option){"help", no_argument, NULL, p->n + 1};
    lo[p->n + 1] = (struct option){"version", no_argument, NULL, p->n + 2};
    lo[p->n + 2] = (struct option){NULL, 0, NULL, 0};
}

int ap_cli_parse(int argc, char **argv, const ap_cli_opt *opts, ap_cli_take *take, void *ctx,
                 int operands)
{
    parser p = {opts, 0, take, ctx};
    while (opts[p.n].name)
        p.n++;
    struct option lo[p.n + 3];
    long_options(&p, lo);
    /* optind 0 is glibc's full reset, so each parse starts afresh; with
     * opterr 0 and the leading ':' getopt prints nothing: the messages are
     * all ours. */
    optind = 0;
    opterr = 0;
    int c, rc = AP_CLI_GO;
    while (rc == AP_CLI_GO && (c = getopt_long(argc, argv, ":", lo, NULL)) != -1)
        rc = answer(&p, lo, c, argv);
    if (rc == AP_CLI_GO && !operands && optind < argc)
        return ap_cli_bad("unexpected argument '%s' (fix: remove it, or put its option before it)",
                          argv[optind]);
    return rc;
}

int ap_cli_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

int ap_cli_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int ap_cli_files(int argc, char **argv, const char *mode, const char *what,
                 const char *example)
{
    const ap_cli_opt opts[] = {{mode, 'c', NULL, NULL}, {NULL, 0, NULL, NULL}};
    int rc = ap_cli_parse(argc, argv, opts, NULL, NULL, 1);
    if (rc == AP_CLI_GO && optind == argc)
        return ap_cli_bad("--%s needs at least one %s (fix: e.g. --%s %s)", mode, what, mode,
                          example);
    return rc;
}
