/* ap_cosim: argument parsing, signals and printing for the co-simulation. */
#include "app/ap_cosim.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/ap_cli.h"
#include "cosim/cs_replay.h"
#include "cosim/cs_run.h"
#include "cosim/cs_watchdog.h"
#include "fmu/fi_fmu.h"

/* The one piece of process-wide state: a signal handler can only reach a
 * global.  The run loop polls it and ends the trial cleanly. */
static volatile int interrupted;

/* SIGINT or SIGTERM: from outside, the run ends cleanly; sent by an FMU to
 * its own process, the watchdog names the call and ends the run as failed. */
static void on_signal(int sig, siginfo_t *si, void *uc)
{
    (void)uc;
    cs_watchdog_signal(sig, si);
    interrupted = 1;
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

#define EXAMPLE_EXPERIMENT "tools/experiments/crawler-learning.yaml"
#define EXAMPLE_FMU "build/fmus/atron_basic.fmu"

typedef struct {
    const char *experiment, *robot, *fmu, *out;
    long seed, iterations;
    double duration, poses_every, fmu_timeout; /* poses_every < 0: the experiment's */
    int quiet, overwrite;
} run_args;

static const ap_cli_opt run_opts[] = {
    {"experiment", 'e', "an experiment file", EXAMPLE_EXPERIMENT},
    {"robot", 'r', "a robot file", "robots/atron-crawler.yaml"},
    {"fmu", 'f', "an FMU", EXAMPLE_FMU},
    {"seed", 's', "an integer in [0, 2147483647]", "7"},
    {"iterations", 'i', "an integer in [1, 10000000]", "250"},
    {"duration", 'd', "a positive number of seconds", "1750"},
    {"out", 'o', "a folder", "runs/crawler"},
    {"poses-every", 'p', "a number of seconds >= 0", "1"},
    {"overwrite", 'w', NULL, NULL},
    {"quiet", 'q', NULL, NULL},
    {"fmu-timeout", 'T', "seconds in (0, 86400]", "60"},
    {NULL, 0, NULL, NULL},
};

/* --fmu-timeout: how long one FMU call may take before the run is ended. */
static int take_timeout(const char *v, double *out)
{
    return ap_cli_double(v, out) || !(*out > 0 && *out <= CS_FMU_TIMEOUT_MAX) ? -1 : 0;
}

/* The watchdog of every FMU call (cs_watchdog.h), for the run or replay. */
static int start_watchdog(double timeout_s, const char *fmu)
{
    cs_watchdog_opts w = {timeout_s, &interrupted, fmu, NULL, NULL, NULL};
    if (cs_watchdog_start(&w) == 0)
        return 0;
    fprintf(stderr, "sim_host: error: cannot start the FMU watchdog thread (fix: raise the "
            "process or thread limit)\n");
    return 1;
}

static int run_take(void *ctx, int id, const char *v)
{
    run_args *a = ctx;
    switch (id) {
    case 'e': a->experiment = v; break;
    case 'r': a->robot = v; break;
    case 'f': a->fmu = v; break;
    case 'o': a->out = v; break;
    case 'w': a->overwrite = 1; break;
    case 'q': a->quiet = 1; break;
    case 's': return ap_cli_long(v, 0, 2147483647L, &a->seed);
    case 'i': return ap_cli_long(v, 1, 10000000L, &a->iterations);
    case 'p': return ap_cli_double(v, &a->poses_every) || a->poses_every < 0 || a->poses_every > 1e4 ? -1 : 0;
    case 'T': return take_timeout(v, &a->fmu_timeout);
    default: return ap_cli_double(v, &a->duration) || a->duration <= 0 ? -1 : 0;
    }
    return 0;
}

/* A run is whole iterations of T: a --duration that is not a multiple of
 * T is refused rather than silently lengthened. */
static int duration_iterations(const run_args *a, cs_experiment *e)
{
    double n = a->duration / e->period;
    if (n > 10000000.0) {
        ap_cli_bad("--duration %g: %g iterations of %g s, more than 10000000 (fix: "
                   "a shorter duration)", a->duration, n, e->period);
        return -1;
    }
    long whole = lround(n);
    if (whole >= 1 && fabs(n - (double)whole) <= 1e-9 * n) {
        e->iterations = (int)whole;
        return 0;
    }
    long lo = (long)floor(n), hi = lo + 1;
    char lower[96] = "";
    if (lo >= 1)
        snprintf(lower, sizeof lower, "--duration %g (%ld iterations) or ", (double)lo * e->period,
                 lo);
    ap_cli_bad("--duration %g s is not a whole number of iterations of T = %g s (fix: give %s"
               "--duration %g (%ld iterations), or --iterations N)", a->duration, e->period, lower,
               (double)hi * e->period, hi);
    return -1;
}

/* The command line, then the experiment it names with its overrides:
 * AP_CLI_GO, or the exit code. */
static int run_setup(int argc, char **argv, run_args *a, cs_experiment *e)
{
    int rc = ap_cli_parse(argc, argv, run_opts, run_take, a, 0);
    if (rc != AP_CLI_GO)
        return rc;
    if (!a->experiment)
        return ap_cli_bad("no experiment file (fix: give one, e.g. --experiment "
                          EXAMPLE_EXPERIMENT ")");
    if (a->iterations && a->duration > 0)
        return ap_cli_bad("--iterations and --duration both given (fix: give one of them)");
    sh_err err = {0};
    if (cs_experiment_load(a->experiment, e, &err)) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    if ((a->robot && set_path(e->robot, sizeof e->robot, a->robot)) ||
        (a->fmu && set_path(e->fmu, sizeof e->fmu, a->fmu)))
        return ap_cli_bad("--robot or --fmu: the path is longer than %zu characters (fix: give a "
                          "shorter one)", sizeof e->robot - 1);
    if (a->robot)
        e->robot_line = 0;
    if (a->fmu)
        e->fmu_line = 0;
    if (a->iterations)
        e->iterations = (int)a->iterations;
    if (a->poses_every >= 0)
        e->poses_every = a->poses_every;
    if (a->duration > 0 && duration_iterations(a, e))
        return 2;
    if (!e->robot[0] || !e->fmu[0]) {
        fprintf(stderr, "sim_host: error: %s: no %s (fix: add '%s: %s' to the experiment or pass "
                "%s)\n", a->experiment, e->robot[0] ? "FMU" : "robot", e->robot[0] ? "fmu" : "robot",
                e->robot[0] ? "FILE.fmu" : "FILE.yaml", e->robot[0] ? "--fmu" : "--robot");
        return 2;
    }
    return AP_CLI_GO;
}

/* The trial's end: its line on stdout, anything short of done on stderr. */
static int run_report(const cs_result *r, const run_args *a)
{
    if (!a->quiet)
        printf("sim_host: %s after %d iterations (%.0f s simulated in %.2f s, %.0fx real time, "
               "%.2f s of it in physics); velocity %.2f cm/s in the first tenth, %.2f cm/s in the "
               "last; %d failed modules\n",
               cs_outcome_name(r->outcome), r->iterations, r->sim_s, r->wall_s,
               r->wall_s > 0 ? r->sim_s / r->wall_s : 0, r->physics_wall_s,
               100 * r->mean_velocity_first, 100 * r->mean_velocity_last, r->failed_modules);
    if (r->outcome == CS_OUTCOME_INTERRUPTED) {
        fprintf(stderr, "sim_host: interrupted; the log so far is %s/run.lcmlog.part and no "
                "summary was written\n", a->out);
        return 130;
    }
    if (r->outcome != CS_OUTCOME_COMPLETED)
        fprintf(stderr, "sim_host: the trial ended early after %d iterations: %s (%s); log and "
                "summary are in %s/\n", r->iterations, cs_outcome_name(r->outcome), r->detail,
                a->out);
    return r->outcome == CS_OUTCOME_COMPLETED ? 0 : 3;
}

int ap_cosim_run(int argc, char **argv)
{
    run_args a = {.out = "runs/latest", .seed = 1, .poses_every = -1,
                  .fmu_timeout = CS_FMU_TIMEOUT_DEFAULT};
    cs_experiment e;
    int rc = run_setup(argc, argv, &a, &e);
    if (rc != AP_CLI_GO)
        return rc;
    struct sigaction sa = {.sa_sigaction = on_signal, .sa_flags = SA_SIGINFO};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* Over a file-size limit a write must fail (EFBIG) like a full disk,
     * so the run reports it, instead of the signal killing the process. */
    signal(SIGXFSZ, SIG_IGN);
    printer pr = {e.iterations >= 100 ? 10 : 1, 0};
    cs_opts o = {&e, (uint64_t)a.seed, a.out, a.overwrite, !a.quiet && isatty(STDERR_FILENO),
                 &interrupted, a.quiet ? NULL : print_iteration, &pr};
    cs_result r;
    sh_err err = {0};
    if (!a.quiet)
        printf("sim_host: %s on %s, %d iterations of %.3g s, seed %ld -> %s/\n", e.fmu, e.robot,
               e.iterations, e.period, a.seed, a.out);
    fflush(stdout);
    if (start_watchdog(a.fmu_timeout, e.fmu))
        return 1;
    rc = cs_run(&o, &r, &err);
    cs_watchdog_stop();
    if (rc) {
        fprintf(stderr, "%ssim_host: error: %s\n", o.progress ? "\n" : "", err.msg);
        return 1;
    }
    return run_report(&r, &a);
}

static int parse_set(const char *v, cs_param *p)
{
    const char *eq = strchr(v, '=');
    if (!eq || eq == v || (size_t)(eq - v) >= sizeof p->name)
        return -1;
    memcpy(p->name, v, (size_t)(eq - v));
    p->name[eq - v] = 0;
    return ap_cli_double(eq + 1, &p->value);
}

static const ap_cli_opt replay_opts[] = {
    {"replay", 'l', "a run log", "runs/crawler/run.lcmlog"},
    {"fmu", 'f', "an FMU", EXAMPLE_FMU},
    {"experiment", 'e', "an experiment file", EXAMPLE_EXPERIMENT},
    {"set", 's', "NAME=NUMBER", "alpha=0.2"},
    {"fmu-timeout", 'T', "seconds in (0, 86400]", "60"},
    {NULL, 0, NULL, NULL},
};

typedef struct {
    cs_replay_opts o;
    double fmu_timeout;
} replay_args;

static int replay_take(void *ctx, int id, const char *v)
{
    replay_args *a = ctx;
    cs_replay_opts *o = &a->o;
    switch (id) {
    case 'T': return take_timeout(v, &a->fmu_timeout);
    case 'l': o->log = v; break;
    case 'f': o->fmu = v; break;
    case 'e': o->experiment = v; break;
    default:
        if (o->n_set == CS_MAX_PARAMS)
            return ap_cli_bad("--set %s: more than %d --set options (fix: change at most %d "
                              "parameters in one replay)", v, CS_MAX_PARAMS, CS_MAX_PARAMS);
        return parse_set(v, &o->set[o->n_set++]);
    }
    return 0;
}

int ap_cosim_replay(int argc, char **argv)
{
    replay_args a = {.fmu_timeout = CS_FMU_TIMEOUT_DEFAULT};
    int rc = ap_cli_parse(argc, argv, replay_opts, replay_take, &a, 0);
    if (rc != AP_CLI_GO)
        return rc;
    const cs_replay_opts o = a.o;
    cs_replay_result r;
    sh_err err = {0};
    if (start_watchdog(a.fmu_timeout, o.fmu ? o.fmu : "the log's FMU"))
        return 1;
    rc = cs_replay(&o, &r, &err);
    cs_watchdog_stop();
    if (rc) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    printf("replay: %s\n", r.sources);
    if (r.note[0])
        printf("replay: note: %s\n", r.note);
    if (r.diverged) {
        printf("replay: first divergence at t = %.3f s, module %s (%d), variable %s: %s\n", r.time,
               r.module_name, r.module, r.variable, r.detail);
        return 1;
    }
    printf("replay: no divergence: %ld steps, %ld learner states, %ld messages and %ld modules' "
           "commands match %s\n", r.steps, r.states_checked, r.messages_checked, r.commands_checked,
           o.log);
    return 0;
}

/* In the child: the loader's every check and the load itself (extraction,
 * dlopen: the binary's constructors run, symbols), under the watchdog. */
static int check_one_fmu(const char *path)
{
    if (start_watchdog(CS_FMU_TIMEOUT_DEFAULT, path))
        return 1;
    sh_err err = {0};
    cs_watchdog_enter("loading the binary (dlopen)", NULL, -1);
    fi_fmu *f = fi_fmu_open(path, &err);
    cs_watchdog_leave();
    if (!f) {
        cs_watchdog_stop();
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    printf("ok: %s: modelIdentifier %s, GUID %s, %zu variables (checked and loaded in a child "
           "process)\n", path, fi_fmu_identifier(f), fi_fmu_guid(f), fi_fmu_var_count(f));
    cs_watchdog_enter("unloading the binary (dlclose)", NULL, -1);
    fi_fmu_close(f);
    cs_watchdog_leave();
    cs_watchdog_stop();
    return 0;
}

/* A binary's constructor runs when it is loaded: in a child process, so
 * whatever it does (crash, hang, exit) is reported and ends nothing else. */
static int check_in_child(const char *path)
{
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "sim_host: error: %s: cannot start a process to check it (fix: raise the "
                "process limit)\n", path);
        return 1;
    }
    if (pid == 0) {
        int rc = check_one_fmu(path);
        fflush(stdout);
        fflush(stderr);
        _exit(rc);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return 1;
    if (WIFEXITED(status))
        return WEXITSTATUS(status) != 0; /* the child said why */
    fprintf(stderr, "sim_host: error: %s: the binary killed the process that loaded it (%s) (fix: "
            "correct the FMU)\n", path, strsignal(WTERMSIG(status)));
    return 1;
}

int ap_cosim_check_fmu(int argc, char **argv)
{
    int rc = ap_cli_files(argc, argv, "check-fmu", "FMU", EXAMPLE_FMU);
    if (rc != AP_CLI_GO)
        return rc;
    int bad = 0;
    for (int i = optind; i < argc; i++)
        bad |= check_in_child(argv[i]);
    return bad;
}
