/* FaultInjector: a test controller that fails on purpose.
 *
 * It has the variable interface of AtronBasic (controller_fmu/README.md),
 * holds its joint at home and counts iterations; from `fail_at` seconds on,
 * the module numbered `fail_module` fails as `fail_kind` says: 0 fmi2Error
 * from every step, 1 fmi2Discard from every step, 2 a NaN actuator
 * command, 3 a NaN in its learner state (q).  The host must then treat
 * that module as failed and go on.
 *
 * The kinds a host cannot survive in-process, which it must report rather
 * than take for success or wait on forever: 4 a segmentation fault, 5
 * abort(), 6 fmi2DoStep never returns, 7 exit(0) inside fmi2DoStep, 8
 * _exit(1) and 9 _exit(0) (no atexit handler runs), 10 a stack overflow,
 * 11 raise(SIGTERM) and 12 raise(SIGINT) to its own process, 13 a hang
 * that ignores SIGINT and SIGTERM first.  And
 * an instance named `hang_in_instantiate` never returns from
 * fmi2Instantiate (before any parameter can be set).  A hang sleeps, so it
 * costs no CPU, and ignores the signals that end the sleep. */
#include "fmu_model.h"
#include "gl_config.h"
#include "model_common.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    int32_t module_id, seed, connectors, fail_module, fail_kind;
    double period, fail_at;
    double reward, angle;
    int32_t reward_count;
    int32_t msg_in[GL_MAX_CONNECTORS];
    int32_t iteration, action, mode;
    double command;
    int32_t msg_out[GL_MAX_CONNECTORS];
    double q[3];
} fault_data;

#define OFF(f) offsetof(fault_data, f)

static const fmu_var_group groups[] = {
    PARAM_INT("module_id", OFF(module_id), 0, 0, 65535, "module number"),
    PARAM_INT("seed", OFF(seed), 1, 0, 2147483647, "unused"),
    PARAM_INT("connectors", OFF(connectors), 8, 0, GL_MAX_CONNECTORS, "unused"),
    PARAM_INT("fail_module", OFF(fail_module), -1, -1, 65535, "module that fails; -1 = none"),
    PARAM_INT("fail_kind", OFF(fail_kind), 0, 0, 13,
              "0 error, 1 discard, 2 NaN command, 3 NaN q, 4 segfault, 5 abort, 6 hang, 7 exit(0), "
              "8 _exit(1), 9 _exit(0), 10 stack overflow, 11 raise SIGTERM, 12 raise SIGINT, "
              "13 hang ignoring SIGINT/SIGTERM"),
    PARAM_REAL("period", OFF(period), 7.0, MIN_PERIOD, 1e6, "s", "learning iteration T"),
    PARAM_REAL("fail_at", OFF(fail_at), 0, 0, 1e9, "s", "time from which fmi2DoStep fails"),
    INPUT_REAL("reward", OFF(reward), "m/s", "shared reward"),
    INPUT_REAL("angle", OFF(angle), "rad", "joint angle"),
    INPUT_REWARD_COUNT(OFF(reward_count)),
    INPUT_MSG("msg_in", OFF(msg_in)),
    OUTPUT_INT("iteration", OFF(iteration), 0, INT32_MAX, "rewards seen", 0),
    OUTPUT_INT("action", OFF(action), 0, 2, "always 0 (HomeStop)", 0),
    OUTPUT_INT("mode", OFF(mode), 0, 1, "always 1 (position)", 0),
    OUTPUT_REAL("command", OFF(command), NULL, "always 0 (home)", 0),
    OUTPUT_MSG("msg_out", OFF(msg_out)),
    LOCAL_REAL("q", OFF(q), "m/s", "always 0", 3),
};

static int check(const void *p, char *msg, size_t len)
{
    (void)p, (void)msg, (void)len;
    return 0;
}

static void setup(void *p, double start_time)
{
    fault_data *d = p;
    (void)start_time;
    d->mode = 1;
}

static void hang(void)
{
    for (;;)
        sleep(1);
}

static void instantiating(const char *instance_name)
{
    if (strcmp(instance_name, "hang_in_instantiate") == 0)
        hang();
}

/* A real invalid write (not raise()): the host sees the fault as it would
 * a bug in a controller.  The pointer is volatile so the compiler cannot
 * see that it is null, nor drop the store (both are volatile). */
static void crash(void)
{
    volatile int *volatile nowhere = NULL;
    *nowhere = 1;
}

/* Recursion without end (the depth is volatile, so the compiler can
 * neither see that nor turn the calls into a loop). */
static volatile int never = -1;

static int deep(int n)
{
    volatile char frame[1024];
    frame[0] = (char)n;
    if (n == never)
        return 0;
    return deep(n + 1) + frame[0];
}

/* No state outside the variable table. */
static int validate(const void *p, char *msg, size_t len)
{
    (void)p, (void)msg, (void)len;
    return 0;
}

static int step(void *p, double time, double h, char *msg, size_t len)
{
    fault_data *d = p;
    (void)h;
    d->iteration = d->reward_count;
    if (d->module_id != d->fail_module || time < d->fail_at)
        return 0;
    switch (d->fail_kind) {
    case 2:
        d->command = NAN;
        return 0;
    case 3:
        d->q[0] = NAN;
        return 0;
    case 4:
        crash();
        return 0;
    case 5:
        abort();
    case 6:
        hang();
        return 0;
    case 7:
        exit(0);
    case 8:
        _exit(1);
    case 9:
        _exit(0);
    case 10:
        return deep(0);
    case 11:
        raise(SIGTERM);
        return 0;
    case 12:
        raise(SIGINT);
        return 0;
    case 13:
        signal(SIGINT, SIG_IGN);
        signal(SIGTERM, SIG_IGN);
        hang();
        return 0;
    default:
        snprintf(msg, len, "injected %s of module %d", d->fail_kind ? "discard" : "failure",
                 (int)d->module_id);
        return d->fail_kind ? FMU_STEP_DISCARD : -1;
    }
}

const fmu_model fmu_the_model = {
    .identifier = "fault_injector",
    .name = "FaultInjector",
    .description = "test controller that fails on purpose",
    .groups = groups,
    .n_groups = sizeof groups / sizeof groups[0],
    .data_size = sizeof(fault_data),
    .default_step = 0.05,
    .default_stop = 140,
    .module_types = "atron",
    .actuators = 1,
    .check = check,
    .setup = setup,
    .step = step,
    .validate = validate,
    .instantiating = instantiating,
};
