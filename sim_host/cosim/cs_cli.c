/* cs_cli: argument parsing, signals and printing for the co-simulation. */
#include "cs_cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cs_replay.h"
#include "fi_fmu.h"
#include "cs_run.h"

/* The one piece of process-wide state: a signal handler can only reach a
 * global.  The run loop polls it and ends the trial cleanly. */
static volatile int interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

void cs_cli_usage(void)
{
    fputs("usage: sim_host --experiment E.yaml [--robot R.yaml] [--fmu F.fmu] [--seed N]\n"
          "                [--iterations N | --duration S] [--out DIR [--overwrite]] [--quiet]\n"
          "       sim_host --replay DIR/run.lcmlog [--fmu F.fmu] [--experiment E.yaml]\n"
          "                [--set NAME=VALUE]...\n"
          "       sim_host --check-fmu F.fmu...\n",
          stderr);
}

static int bad(const char *opt, const char *value, const char *want)
{
    fprintf(stderr, "sim_host: %s %s: %s\n", opt, value ? value : "(missing)", want);
    cs_cli_usage();
    return 2;
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int set_path(char *dst, size_t n, const char *v)
{
    if (strlen(v) >= n)
        return -1;
    strcpy(dst, v);
    return 0;
}

/* One line per `every` iterations: the learning curve as it happens. */
typedef struct {
    int every;
    double sum;
} printer;

static void print_iteration(void *ctx, int iteration, double sim_s, double velocity)
{
    printer *p = ctx;
    p->sum += velocity;
    if (iteration % p->every)
        return;
    /* On a terminal, clear the progress line first. */
    printf("%siteration %6d  t %8.0f s  velocity %6.2f cm/s (mean of the last %d)\n",
           isatty(STDOUT_FILENO) ? "\r\033[K" : "", iteration,
           sim_s, 100 * p->sum / p->every, p->every);
    fflush(stdout);
    p->sum = 0;
}

int cs_cli_run(int argc, char **argv)
{
    const char *experiment = NULL, *robot = NULL, *fmu = NULL, *out = "runs/latest";
    long seed = 1, iterations = 0;
    double duration = 0;
    int quiet = 0, overwrite = 0;
    for (int i = 1; i < argc; i++) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(k, "--quiet") == 0) {
            quiet = 1;
            continue;
        }
        if (strcmp(k, "--overwrite") == 0) {
            overwrite = 1;
            continue;
        }
        if (strcmp(k, "--help") == 0) {
            cs_cli_usage();
            return 0;
        }
        if (!v)
            return bad(k, NULL, "needs a value");
        i++;
        if (strcmp(k, "--experiment") == 0) experiment = v;
        else if (strcmp(k, "--robot") == 0) robot = v;
        else if (strcmp(k, "--fmu") == 0) fmu = v;
        else if (strcmp(k, "--out") == 0) out = v;
        else if (strcmp(k, "--seed") == 0) {
            if (parse_long(v, 0, 2147483647L, &seed))
                return bad(k, v, "expected an integer in [0, 2147483647]");
        } else if (strcmp(k, "--iterations") == 0) {
            if (parse_long(v, 1, 10000000L, &iterations))
                return bad(k, v, "expected an integer in [1, 10000000]");
        } else if (strcmp(k, "--duration") == 0) {
            if (parse_double(v, &duration) || duration <= 0)
                return bad(k, v, "expected a positive number of seconds");
        } else
            return bad(k, v, "unknown option");
    }
    if (!experiment)
        return bad("--experiment", NULL, "an experiment file is needed (e.g. "
                   "tools/experiments/crawler-learning.yaml)");
    if (iterations && duration > 0)
        return bad("--duration", NULL, "give --iterations or --duration, not both");

    cs_experiment e;
    sh_err err = {0};
    if (cs_experiment_load(experiment, &e, &err)) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    if ((robot && set_path(e.robot, sizeof e.robot, robot)) ||
        (fmu && set_path(e.fmu, sizeof e.fmu, fmu)))
        return bad("--robot/--fmu", NULL, "path too long");
    if (iterations)
        e.iterations = (int)iterations;
    if (duration > 0)
        e.iterations = (int)ceil(duration / e.period);
    if (!e.robot[0] || !e.fmu[0]) {
        fprintf(stderr, "sim_host: error: %s: no %s (fix: add '%s: %s' to the experiment or pass "
                "%s)\n", experiment, e.robot[0] ? "FMU" : "robot", e.robot[0] ? "fmu" : "robot",
                e.robot[0] ? "FILE.fmu" : "FILE.yaml", e.robot[0] ? "--fmu" : "--robot");
        return 2;
    }

    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    /* Over a file-size limit a write must fail (EFBIG) like a full disk,
     * so the run reports it, instead of the signal killing the process. */
    signal(SIGXFSZ, SIG_IGN);
    printer pr = {e.iterations >= 100 ? 10 : 1, 0};
    cs_opts o = {&e, (uint64_t)seed, out, overwrite, !quiet && isatty(STDERR_FILENO), &interrupted,
                 quiet ? NULL : print_iteration, &pr};
    cs_result r;
    if (!quiet)
        printf("sim_host: %s on %s, %d iterations of %.3g s, seed %ld -> %s/\n", e.fmu, e.robot,
               e.iterations, e.period, seed, out);
    fflush(stdout);
    if (cs_run(&o, &r, &err)) {
        fprintf(stderr, "%ssim_host: error: %s\n", o.progress ? "\n" : "", err.msg);
        return 1;
    }
    if (!quiet)
        printf("sim_host: %s after %d iterations (%.0f s simulated in %.2f s, %.0fx real time, "
               "%.2f s of it in physics); velocity %.2f cm/s in the first tenth, %.2f cm/s in the "
               "last; %d failed modules\n",
               cs_outcome_name(r.outcome), r.iterations, r.sim_s, r.wall_s,
               r.wall_s > 0 ? r.sim_s / r.wall_s : 0, r.physics_wall_s, 100 * r.mean_velocity_first,
               100 * r.mean_velocity_last, r.failed_modules);
    if (r.outcome == CS_OUTCOME_INTERRUPTED) {
        fprintf(stderr, "sim_host: interrupted; the log so far is %s/run.lcmlog.part and no "
                "summary was written\n", out);
        return 130;
    }
    if (r.outcome != CS_OUTCOME_COMPLETED)
        fprintf(stderr, "sim_host: the trial ended early after %d iterations: %s (%s); log and "
                "summary are in %s/\n", r.iterations, cs_outcome_name(r.outcome), r.detail, out);
    return r.outcome == CS_OUTCOME_COMPLETED ? 0 : 3;
}

static int parse_set(const char *v, cs_param *p)
{
    const char *eq = strchr(v, '=');
    if (!eq || eq == v || (size_t)(eq - v) >= sizeof p->name)
        return -1;
    memcpy(p->name, v, (size_t)(eq - v));
    p->name[eq - v] = 0;
    return parse_double(eq + 1, &p->value);
}

int cs_cli_replay(int argc, char **argv)
{
    cs_replay_opts o = {0};
    for (int i = 1; i < argc; i++) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v)
            return bad(k, NULL, "needs a value");
        i++;
        if (strcmp(k, "--replay") == 0) o.log = v;
        else if (strcmp(k, "--fmu") == 0) o.fmu = v;
        else if (strcmp(k, "--experiment") == 0) o.experiment = v;
        else if (strcmp(k, "--set") == 0) {
            if (o.n_set == CS_MAX_PARAMS || parse_set(v, &o.set[o.n_set++]))
                return bad(k, v, "expected NAME=NUMBER, e.g. alpha=0.2");
        } else
            return bad(k, v, "unknown option");
    }
    cs_replay_result r;
    sh_err err = {0};
    if (cs_replay(&o, &r, &err)) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    if (r.diverged) {
        printf("replay: first divergence at t = %.3f s, module %s (%d), variable %s: %s\n", r.time,
               r.module_name, r.module, r.variable, r.detail);
        return 1;
    }
    printf("replay: no divergence: %ld steps, %ld learner states and %ld messages match %s\n",
           r.steps, r.states_checked, r.messages_checked, o.log);
    return 0;
}

int cs_cli_check_fmu(int argc, char **argv)
{
    int bad = 0;
    for (int i = 2; i < argc; i++) {
        sh_err err = {0};
        fi_fmu *f = fi_fmu_inspect(argv[i], &err);
        if (!f) {
            fprintf(stderr, "sim_host: error: %s\n", err.msg);
            bad = 1;
            continue;
        }
        printf("ok: %s: modelIdentifier %s, GUID %s, %zu variables (checked, not loaded)\n",
               argv[i], fi_fmu_identifier(f), fi_fmu_guid(f), fi_fmu_var_count(f));
        fi_fmu_close(f);
    }
    if (argc < 3)
        cs_cli_usage();
    return argc < 3 ? 2 : bad;
}
