/* GaitTable: the paper's gait-table learning strategy on one module.
 *
 * The module owns `actuators` columns of a gait table with `rows` rows; one
 * learning process per entry picks a set-point (gl_gait_table.h).  Every
 * actuator is commanded in position mode to pose + set-point of the row
 * active at the current phase of the iteration.  The defaults for each
 * module type come from the FMU's config.h. */
#include "config.h"
#include "fmu_model.h"
#include "gl_actuator.h"
#include "gl_gait_table.h"
#include "gl_iteration.h"
#include "model_common.h"

#include <stdio.h>

typedef struct {
    /* parameters */
    int32_t module_id, seed, team_seed, strategy, connectors, actuators, rows, n_setpoints;
    double alpha, epsilon, period, timeout;
    double setpoint[GL_MAX_ACTIONS];
    double pose[GL_MAX_ACTUATORS];
    /* inputs */
    double reward;
    int32_t reward_count;
    int32_t msg_in[GL_MAX_CONNECTORS];
    /* outputs */
    int32_t iteration;
    int32_t mode[GL_MAX_ACTUATORS];
    double command[GL_MAX_ACTUATORS];
    int32_t entry[GL_MAX_ROWS][GL_MAX_ACTUATORS];
    int32_t msg_out[GL_MAX_CONNECTORS];
    /* locals */
    double q[GL_MAX_ROWS][GL_MAX_ACTUATORS][GL_MAX_ACTIONS];
    /* state */
    gl_table_config cfg;
    gl_iteration_config icfg;
    gl_iteration clock;
    gl_gait_table table;
} table_data;

#define OFF(f) offsetof(table_data, f)

static const double default_setpoints[GL_MAX_ACTIONS] = DEFAULT_SETPOINTS;
static const double default_pose[GL_MAX_ACTUATORS] = {0};

static const fmu_enum strategy_enum = {"Strategy", strategy_items, strategy_item_descriptions, 4};

static const fmu_var_group groups[] = {
    PARAM_INT("module_id", OFF(module_id), 0, 0, 65535, "module number; selects this module's random streams"),
    PARAM_INT("seed", OFF(seed), 1, 0, 2147483647, "seed of the trial"),
    PARAM_INT("team_seed", OFF(team_seed), 1, 0, 2147483647,
              "seed shared by all modules of the robot (blind random search only)"),
    PARAM_ENUM("strategy", OFF(strategy), GL_STRATEGY_PAPER, &strategy_enum, "learning strategy"),
    PARAM_INT("connectors", OFF(connectors), DEFAULT_CONNECTORS, 0, GL_MAX_CONNECTORS,
              "connectors used for messages (msg_in[1..connectors], msg_out[1..connectors])"),
    PARAM_INT("actuators", OFF(actuators), DEFAULT_ACTUATORS, 1, GL_MAX_ACTUATORS,
              "gait-table columns owned by this module"),
    PARAM_INT("rows", OFF(rows), DEFAULT_ROWS, 1, GL_MAX_ROWS, "gait-table rows per iteration"),
    PARAM_INT("setpoints", OFF(n_setpoints), DEFAULT_N_SETPOINTS, 1, GL_MAX_ACTIONS,
              "number of set-points an entry chooses from"),
    PARAM_REAL("alpha", OFF(alpha), DEFAULT_ALPHA, MIN_ALPHA, 1, NULL, "EMA smoothing factor"),
    PARAM_REAL("epsilon", OFF(epsilon), DEFAULT_EPSILON, 0, 1, NULL,
               "exploration probability per entry; blind search: probability of a new random table"),
    PARAM_REAL("period", OFF(period), DEFAULT_PERIOD, MIN_PERIOD, 1e6, "s",
               "learning iteration T; a communication step may be at most one row, T / rows"),
    PARAM_REAL("reward_timeout", OFF(timeout), 0.2, 0, 10, NULL,
               "start the next iteration alone after T * (1 + this) without reward or SYNC"),
    PARAM_REALS("setpoint", OFF(setpoint), default_setpoints, -GL_PI, GL_PI, "rad",
                "set-point [s] (index s - 1 in entry); only the first `setpoints` are used",
                GL_MAX_ACTIONS),
    PARAM_REALS("pose", OFF(pose), default_pose, -GL_PI, GL_PI, "rad",
                "initial pose of actuator [k]; set-points are relative to it", GL_MAX_ACTUATORS),
    INPUT_REWARD(OFF(reward)),
    INPUT_REWARD_COUNT(OFF(reward_count)),
    INPUT_MSG("msg_in", OFF(msg_in)),
    OUTPUT_INT("iteration", OFF(iteration), 0, INT32_MAX, "current learning iteration (from 0)", 0),
    OUTPUT_ENUM("mode", OFF(mode), &mode_enum,
                "mode of actuator [k]: position for used actuators, velocity (with command 0) "
                "for unused ones", GL_MAX_ACTUATORS),
    OUTPUT_REAL("command", OFF(command), "rad", "target angle of actuator [k] (0 if unused)",
                GL_MAX_ACTUATORS),
    OUTPUT_INT("entry", OFF(entry), -1, GL_MAX_ACTIONS - 1,
               "set-point chosen by gait-table entry [row, actuator], as a 0-based index "
               "(0 = setpoint[1]) under these 1-based names; -1 for an unused entry",
               GL_MAX_ROWS, GL_MAX_ACTUATORS),
    OUTPUT_MSG("msg_out", OFF(msg_out)),
    LOCAL_REAL("q", OFF(q), "m/s",
               "value estimate of entry [row, actuator] for set-point [s] (0 where unused)",
               GL_MAX_ROWS, GL_MAX_ACTUATORS, GL_MAX_ACTIONS),
};

static gl_table_config table_config(const table_data *d)
{
    gl_table_config c = {
        .learner = {(gl_strategy)d->strategy, (gl_real)d->alpha, (gl_real)d->epsilon,
                    (uint8_t)d->n_setpoints},
        .actuators = (uint8_t)d->actuators,
        .rows = (uint8_t)d->rows,
        .team_seed = (uint32_t)d->team_seed,
    };
    for (int s = 0; s < GL_MAX_ACTIONS; s++)
        c.setpoint[s] = (gl_real)d->setpoint[s];
    for (int k = 0; k < GL_MAX_ACTUATORS; k++)
        c.pose[k] = (gl_real)d->pose[k];
    return c;
}

/* The core's own check of the whole table configuration: the learners'
 * settings (with model_check_learner's message) and the table's shape. */
static int check(const void *p, char *msg, size_t len)
{
    gl_table_config c = table_config(p);
    const char *field;
    if (gl_table_config_check(&c, &field) == 0)
        return 0;
    if (model_check_learner(&c.learner, msg, len) != 0)
        return -1;
    snprintf(msg, len, "parameter %s is out of range (a table of 1..%d rows by 1..%d actuators)", field,
             GL_MAX_ROWS, GL_MAX_ACTUATORS);
    return -1;
}

static void publish(table_data *d, double now)
{
    gl_real phase = gl_iteration_phase(&d->clock, &d->icfg, (gl_real)now);
    for (int k = 0; k < GL_MAX_ACTUATORS; k++) {
        bool used = k < d->actuators;
        d->mode[k] = used ? GL_MODE_POSITION : 0;
        d->command[k] = used ? gl_table_target(&d->table, &d->cfg, (uint8_t)k, phase) : 0;
    }
    for (int r = 0; r < GL_MAX_ROWS; r++)
        for (int k = 0; k < GL_MAX_ACTUATORS; k++)
            d->entry[r][k] = -1; /* not a valid index: the entry is unused */
    for (int r = 0; r < d->rows; r++)
        for (int k = 0; k < d->actuators; k++) {
            const gl_learner *l = &d->table.entry[r * d->actuators + k];
            d->entry[r][k] = l->action;
            for (int s = 0; s < d->n_setpoints; s++)
                d->q[r][k][s] = l->q[s];
        }
    d->iteration = d->clock.iteration;
    int32_t msg = gl_iteration_message(&d->clock);
    for (int c = 0; c < GL_MAX_CONNECTORS; c++)
        d->msg_out[c] = c < d->connectors ? msg : 0;
}

static void setup(void *p, double start_time)
{
    table_data *d = p;
    d->cfg = table_config(d);
    d->icfg = (gl_iteration_config){(gl_real)d->period, (gl_real)d->timeout};
    gl_iteration_init(&d->clock, (gl_real)start_time);
    gl_table_init(&d->table, &d->cfg, (uint32_t)d->seed, (uint32_t)d->module_id);
    publish(d, start_time);
}

static int validate(const void *p, char *msg, size_t len)
{
    const table_data *d = p;
    gl_table_config cfg = table_config(d);
    gl_iteration_config icfg = {(gl_real)d->period, (gl_real)d->timeout};
    const char *what = NULL;
    if (!gl_table_config_equal(&d->cfg, &cfg) || !gl_iteration_config_equal(&d->icfg, &icfg))
        what = "the gait-table settings differ from the parameters";
    else if (gl_table_state_check(&d->table, &cfg, &what) == 0 &&
             gl_iteration_state_check(&d->clock, &what) == 0)
        return 0;
    snprintf(msg, len, "%s", what);
    return -1;
}

/* A step may cover several iteration boundaries (gl_iteration_tick), but
 * not more than one gait-table row: the commands are sampled once per
 * step, so a longer step would skip rows.  Such a step is refused before
 * anything changes. */
static int step(void *p, double time, double h, char *msg, size_t len)
{
    table_data *d = p;
    double row = d->period / d->rows;
    if (h > row * (1 + 1e-9)) {
        snprintf(msg, len, "communication step %g s is longer than one gait-table row "
                 "(period / rows = %g s): rows would be skipped; use steps of at most %g s",
                 h, row, row);
        return FMU_STEP_DISCARD;
    }
    gl_boundary b = gl_iteration_tick(&d->clock, &d->icfg, (gl_real)time, (gl_real)(time + h),
                                      d->reward_count, d->msg_in, (unsigned)d->connectors);
    if (b == GL_BOUNDARY_REWARD)
        gl_table_reward(&d->table, &d->cfg, (gl_real)d->reward, d->clock.iteration);
    publish(d, time + h);
    return 0;
}

CONFIGURED_MODEL(table_data);
