/* Shorthands for the variable tables of the controller models. */
#ifndef MODEL_COMMON_H
#define MODEL_COMMON_H

#include "fmu_model.h"
#include "gl_config.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

/* Ranges are inclusive, as in FMI, and are exactly what a set accepts. */
#define PARAM_INT(n, off, start, lo, hi, desc) \
    {n, {0}, FMU_INTEGER, FMU_PARAMETER, off, start, NULL, lo, hi, NULL, desc, NULL}
#define PARAM_ENUM(n, off, start, type, desc)                                       \
    {n, {0}, FMU_INTEGER, FMU_PARAMETER, off, start, NULL, 0, (type)->n_items - 1, NULL, desc, \
     type}
#define PARAM_REAL(n, off, start, lo, hi, unit, desc) \
    {n, {0}, FMU_REAL, FMU_PARAMETER, off, start, NULL, lo, hi, unit, desc, NULL}
#define PARAM_REALS(n, off, starts, lo, hi, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_PARAMETER, off, 0, starts, lo, hi, unit, desc, NULL}
#define INPUT_REAL(n, off, unit, desc) \
    {n, {0}, FMU_REAL, FMU_INPUT, off, 0, NULL, -DBL_MAX, DBL_MAX, unit, desc, NULL}
#define INPUT_INT(n, off, start, lo, hi, desc) \
    {n, {0}, FMU_INTEGER, FMU_INPUT, off, start, NULL, lo, hi, NULL, desc, NULL}
#define INPUT_MSG(n, off)                                                              \
    {n, {GL_MAX_CONNECTORS}, FMU_INTEGER, FMU_INPUT, off, 0, NULL, INT32_MIN, INT32_MAX, NULL, \
     "message word arriving on connector [c] this step (c = connector number + 1); 0 = none", NULL}
#define OUTPUT_INT(n, off, lo, hi, desc, ...) \
    {n, {__VA_ARGS__}, FMU_INTEGER, FMU_OUTPUT, off, 0, NULL, lo, hi, NULL, desc, NULL}
#define OUTPUT_ENUM(n, off, type, desc, ...)                                                   \
    {n, {__VA_ARGS__}, FMU_INTEGER, FMU_OUTPUT, off, 0, NULL, 0, (type)->n_items - 1, NULL, desc, \
     type}
#define OUTPUT_REAL(n, off, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_OUTPUT, off, 0, NULL, -DBL_MAX, DBL_MAX, unit, desc, NULL}
#define OUTPUT_MSG(n, off)                                                               \
    OUTPUT_INT(n, off, INT32_MIN, INT32_MAX,                                             \
               "message word to send on connector [c] (c = connector number + 1); 0 = none", \
               GL_MAX_CONNECTORS)
#define LOCAL_REAL(n, off, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_LOCAL, off, 0, NULL, -DBL_MAX, DBL_MAX, unit, desc, NULL}

/* Smallest accepted values of parameters that must be positive: FMI ranges
 * are closed, so the declared minimum is the smallest value that works. */
#define MIN_ALPHA  1e-6  /* below this a trial of any length learns nothing */
#define MIN_PERIOD 0.01  /* s; one M-TRAN communication step */
#define MIN_SPEED  1e-3  /* rad/s */

/* The reward broadcast: `reward` with its count, which starts at 1 so that
 * 0, the value of an input no one set, means "no reward yet" (as 0 on
 * msg_in means "no message"); count k + 1 ends iteration k. */
#define INPUT_REWARD(off) \
    INPUT_REAL("reward", off, "m/s", "shared reward: the latest, of iteration reward_count - 1")
#define INPUT_REWARD_COUNT(off)                                                          \
    INPUT_INT("reward_count", off, 0, 0, INT32_MAX,                                      \
              "rewards broadcast so far: the reward of iteration k comes with reward_count = " \
              "k + 1; 0 = none yet")

static const char *const strategy_items[] = {"paper", "ase", "random", "blind_search"};
static const char *const strategy_item_descriptions[] = {
    "the paper's Algorithm 1: repeat when max(Q) < R",
    "the authors' C code: repeat when R > Q[A]",
    "a uniformly random action every iteration (paper's baseline)",
    "blind random search over whole gait tables (paper's second baseline)"};
static const char *const mode_items[] = {"velocity", "position"};
static const char *const mode_item_descriptions[] = {
    "command is a joint speed in rad/s", "command is a joint angle in rad"};
static const fmu_enum mode_enum = {"ActuatorMode", mode_items, mode_item_descriptions, 2};

/* The model descriptor of a model whose FMUs differ only by their config.h
 * (MODEL_IDENTIFIER, MODEL_NAME, MODEL_DESCRIPTION, MODULE_TYPES and the
 * DEFAULT_* values): the file defines its data type, its variable table
 * `groups` and check, setup, step and validate, then writes
 * CONFIGURED_MODEL(its data type); at file level. */
#define CONFIGURED_MODEL(data_type)                                                \
    const fmu_model fmu_the_model = {                                                \
        .identifier = MODEL_IDENTIFIER,                                              \
        .name = MODEL_NAME,                                                          \
        .description = MODEL_DESCRIPTION,                                            \
        .groups = groups,                                                            \
        .n_groups = sizeof groups / sizeof groups[0],                                \
        .data_size = sizeof(data_type),                                              \
        .default_step = DEFAULT_STEP,                                                \
        .default_stop = 20 * DEFAULT_PERIOD, /* 20 iterations of the default T */    \
        .module_types = MODULE_TYPES,                                                \
        .actuators = DEFAULT_ACTUATORS,                                              \
        .check = check,                                                              \
        .setup = setup,                                                              \
        .step = step,                                                                \
        .validate = validate,                                                        \
    }

#include "gl_learner.h"

#include <stdio.h>

/* Range errors are caught on set; this repeats the learner's own check so
 * that a model can never start with settings the core would reject. */
static inline int model_check_learner(const gl_learner_config *cfg, char *msg, size_t len)
{
    const char *field;
    if (gl_learner_config_check(cfg, &field) == 0)
        return 0;
    snprintf(msg, len, "parameter %s is out of range (alpha in (0, 1], epsilon in [0, 1], "
             "1..%d actions or set-points, strategy 0..%d)", field, GL_MAX_ACTIONS,
             GL_STRATEGY_COUNT - 1);
    return -1;
}

#endif
