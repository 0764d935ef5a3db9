/* AtronBasic: the paper's basic strategy on one ATRON module.
 *
 * One learning process chooses among HomeStop, RightRotate and LeftRotate
 * (Algorithm 1); the action runs phase-locked to the learning iteration.
 * Iteration boundaries come from the reward broadcast, or from neighbours'
 * SYNC messages when the broadcast is lost (gl_iteration.h). */
#include "fmu_model.h"
#include "gl_atron_actions.h"
#include "gl_iteration.h"
#include "gl_learner.h"
#include "model_common.h"

#include <stdio.h>

typedef struct {
    /* parameters */
    int32_t module_id, seed, strategy, connectors;
    double alpha, epsilon, period, timeout, speed;
    /* inputs */
    double reward, angle;
    int32_t reward_count;
    int32_t msg_in[GL_MAX_CONNECTORS];
    /* outputs */
    int32_t iteration, action, repeated, mode;
    double command;
    int32_t msg_out[GL_MAX_CONNECTORS];
    /* locals */
    double q[GL_ATRON_N_ACTIONS];
    /* state */
    gl_learner_config cfg;
    gl_iteration_config icfg;
    gl_iteration clock;
    gl_learner learner;
    gl_atron_rhythm rhythm;
} atron_data;

#define OFF(f) offsetof(atron_data, f)

static const fmu_enum strategy_enum = {"Strategy", strategy_items, strategy_item_descriptions, 3};
static const char *const action_items[] = {"HomeStop", "RightRotate", "LeftRotate"};
static const char *const action_item_descriptions[] = {
    "drive the centre joint to its home angle 0 and hold it",
    "one revolution clockwise (the joint angle decreases), phase-locked to the iteration",
    "one revolution counter-clockwise, phase-locked to the iteration"};
static const fmu_enum action_enum = {"AtronAction", action_items, action_item_descriptions, 3};

static const fmu_var_group groups[] = {
    PARAM_INT("module_id", OFF(module_id), 0, 0, 65535, "module number; selects this module's random stream"),
    PARAM_INT("seed", OFF(seed), 1, 0, 2147483647, "seed of the trial"),
    PARAM_ENUM("strategy", OFF(strategy), GL_STRATEGY_PAPER, &strategy_enum, "learning strategy"),
    PARAM_INT("connectors", OFF(connectors), 8, 0, GL_MAX_CONNECTORS,
              "connectors used for messages (msg_in[1..connectors], msg_out[1..connectors])"),
    PARAM_REAL("alpha", OFF(alpha), 0.1, MIN_ALPHA, 1, NULL, "EMA smoothing factor"),
    PARAM_REAL("epsilon", OFF(epsilon), 0.2, 0, 1, NULL, "exploration probability (paper: 1 - epsilon = 0.8)"),
    PARAM_REAL("period", OFF(period), 7.0, MIN_PERIOD, 1e6, "s", "learning iteration T"),
    PARAM_REAL("reward_timeout", OFF(timeout), 0.2, 0, 10,
               NULL, "start the next iteration alone after T * (1 + this) without reward or SYNC"),
    PARAM_REAL("speed", OFF(speed), 1.047, MIN_SPEED, 100, "rad/s", "commanded rotation speed"),
    INPUT_REWARD(OFF(reward)),
    {"angle", {0}, FMU_REAL, FMU_INPUT, OFF(angle), 0, NULL, -1e6, 1e6, "rad",
     "measured centre-joint angle (any wrapping within +-1e6 rad)", NULL},
    INPUT_REWARD_COUNT(OFF(reward_count)),
    INPUT_MSG("msg_in", OFF(msg_in)),
    OUTPUT_INT("iteration", OFF(iteration), 0, INT32_MAX, "current learning iteration (from 0)", 0),
    OUTPUT_ENUM("action", OFF(action), &action_enum, "action of the current iteration", 0),
    OUTPUT_INT("repeated", OFF(repeated), 0, 1, "1 if the action repeats by the heuristic", 0),
    OUTPUT_ENUM("mode", OFF(mode), &mode_enum, "actuator mode of the centre joint", 0),
    OUTPUT_REAL("command", OFF(command), NULL,
                "centre-joint command; its unit depends on mode: rad/s when mode = velocity (0), "
                "rad when mode = position (1), so no single unit is declared", 0),
    OUTPUT_MSG("msg_out", OFF(msg_out)),
    LOCAL_REAL("q", OFF(q), "m/s", "value estimate Q[A] of action A = index - 1 (AtronAction)",
               GL_ATRON_N_ACTIONS),
};

static int check(const void *p, char *msg, size_t len)
{
    const atron_data *d = p;
    gl_learner_config cfg = {(gl_strategy)d->strategy, (gl_real)d->alpha, (gl_real)d->epsilon,
                             GL_ATRON_N_ACTIONS};
    return model_check_learner(&cfg, msg, len);
}

static void publish(atron_data *d, double now)
{
    gl_real phase = gl_iteration_phase(&d->clock, &d->icfg, (gl_real)now);
    gl_command c = gl_atron_command(&d->rhythm, (gl_atron_action)gl_learner_action(&d->learner),
                                    (gl_real)d->angle, phase, (gl_real)d->speed);
    d->mode = (int32_t)c.mode;
    d->command = c.target;
    d->iteration = d->clock.iteration;
    d->action = gl_learner_action(&d->learner);
    d->repeated = d->learner.repeated;
    for (int a = 0; a < GL_ATRON_N_ACTIONS; a++)
        d->q[a] = d->learner.q[a];
    int32_t msg = gl_iteration_message(&d->clock);
    for (int c = 0; c < GL_MAX_CONNECTORS; c++)
        d->msg_out[c] = c < d->connectors ? msg : 0;
}

static void setup(void *p, double start_time)
{
    atron_data *d = p;
    d->cfg = (gl_learner_config){(gl_strategy)d->strategy, (gl_real)d->alpha,
                                 (gl_real)d->epsilon, GL_ATRON_N_ACTIONS};
    d->icfg = (gl_iteration_config){(gl_real)d->period, (gl_real)d->timeout};
    gl_iteration_init(&d->clock, (gl_real)start_time);
    gl_learner_init(&d->learner, &d->cfg, (uint32_t)d->seed, (uint32_t)d->module_id);
    gl_atron_rhythm_init(&d->rhythm, (gl_real)d->angle);
    publish(d, start_time);
}

/* Everything outside the variable table must be what setup and the steps
 * can produce from these parameters. */
static int validate(const void *p, char *msg, size_t len)
{
    const atron_data *d = p;
    gl_learner_config cfg = {(gl_strategy)d->strategy, (gl_real)d->alpha, (gl_real)d->epsilon,
                             GL_ATRON_N_ACTIONS};
    gl_iteration_config icfg = {(gl_real)d->period, (gl_real)d->timeout};
    const char *what = NULL;
    if (!gl_learner_config_equal(&d->cfg, &cfg) || !gl_iteration_config_equal(&d->icfg, &icfg))
        what = "the learner settings differ from the parameters";
    else if (gl_learner_state_check(&d->learner, &cfg, &what) == 0 &&
             gl_iteration_state_check(&d->clock, &what) == 0 &&
             gl_atron_rhythm_check(&d->rhythm, &what) == 0)
        return 0;
    snprintf(msg, len, "%s", what);
    return -1;
}

/* Any step size: every iteration boundary that falls inside a long step is
 * taken (gl_iteration_tick). */
static int step(void *p, double time, double h, char *msg, size_t len)
{
    (void)msg, (void)len;
    atron_data *d = p;
    gl_boundary b = gl_iteration_tick(&d->clock, &d->icfg, (gl_real)time, (gl_real)(time + h),
                                      d->reward_count, d->msg_in, (unsigned)d->connectors);
    if (b == GL_BOUNDARY_REWARD)
        gl_learner_reward(&d->learner, &d->cfg, (gl_real)d->reward);
    if (b != GL_BOUNDARY_NONE)
        gl_atron_rhythm_begin(&d->rhythm);
    publish(d, time + h);
    return 0;
}

const fmu_model fmu_the_model = {
    .identifier = "atron_basic",
    .name = "AtronBasic",
    .description = "ATRON module controller: the paper's basic distributed learning strategy",
    .groups = groups,
    .n_groups = sizeof groups / sizeof groups[0],
    .data_size = sizeof(atron_data),
    .default_step = 0.05,
    .default_stop = 20 * 7.0, /* 20 iterations of the default T */
    .module_types = "atron",
    .actuators = 1,
    .check = check,
    .setup = setup,
    .step = step,
    .validate = validate,
};
