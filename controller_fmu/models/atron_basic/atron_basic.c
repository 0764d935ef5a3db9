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
    int32_t reward_iteration;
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

static const fmu_var_group groups[] = {
    PARAM_INT("module_id", OFF(module_id), 0, 0, 65535, "module number; selects this module's random stream"),
    PARAM_INT("seed", OFF(seed), 1, 0, 2147483647, "seed of the trial"),
    PARAM_INT("strategy", OFF(strategy), GL_STRATEGY_PAPER, 0, 2,
              "0 = paper (repeat when max(Q) < R), 1 = ASE (repeat when R > Q[A]), 2 = random"),
    PARAM_INT("connectors", OFF(connectors), 8, 0, GL_MAX_CONNECTORS, "connectors used for messages"),
    PARAM_REAL_OPEN("alpha", OFF(alpha), 0.1, 0, 1, NULL, "EMA smoothing factor, (0, 1]"),
    PARAM_REAL("epsilon", OFF(epsilon), 0.2, 0, 1, NULL, "exploration probability (paper: 1 - epsilon = 0.8)"),
    PARAM_REAL_OPEN("period", OFF(period), 7.0, 0, 1e6, "s", "learning iteration T"),
    PARAM_REAL("reward_timeout", OFF(timeout), 0.2, 0, 10,
               NULL, "start the next iteration alone after T * (1 + this) without reward or SYNC"),
    PARAM_REAL_OPEN("speed", OFF(speed), 1.047, 0, 100, "rad/s", "commanded rotation speed"),
    INPUT_REAL("reward", OFF(reward), "m/s", "shared reward of iteration reward_iteration"),
    INPUT_REAL("angle", OFF(angle), "rad", "measured centre-joint angle (any wrapping)"),
    INPUT_INT("reward_iteration", OFF(reward_iteration), -1, -1, "iteration the reward belongs to; -1 = none yet"),
    INPUT_MSG("msg_in", OFF(msg_in)),
    OUTPUT_INT("iteration", OFF(iteration), "current learning iteration", 0),
    OUTPUT_INT("action", OFF(action), "0 = HomeStop, 1 = RightRotate, 2 = LeftRotate", 0),
    OUTPUT_INT("repeated", OFF(repeated), "1 if the action repeats by the heuristic", 0),
    OUTPUT_INT("mode", OFF(mode), "actuator mode: 0 = velocity, 1 = position", 0),
    OUTPUT_REAL("command", OFF(command), NULL, "rad/s in velocity mode, rad in position mode", 0),
    OUTPUT_MSG("msg_out", OFF(msg_out)),
    LOCAL_REAL("q", OFF(q), "m/s", "action value estimate Q[A]", GL_ATRON_N_ACTIONS),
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

static int step(void *p, double time, double h, char *msg, size_t len)
{
    (void)msg, (void)len;
    atron_data *d = p;
    gl_boundary b = gl_iteration_tick(&d->clock, &d->icfg, (gl_real)time, d->reward_iteration,
                                      d->msg_in, (unsigned)d->connectors);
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
    .check = check,
    .setup = setup,
    .step = step,
};
