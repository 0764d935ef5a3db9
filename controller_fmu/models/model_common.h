/* Shorthands for the variable tables of the controller models. */
#ifndef MODEL_COMMON_H
#define MODEL_COMMON_H

#include "fmu_model.h"
#include "gl_config.h"

#include <math.h>
#include <stdint.h>

#define PARAM_INT(n, off, start, lo, hi, desc) \
    {n, {0}, FMU_INTEGER, FMU_PARAMETER, off, start, NULL, lo, hi, 0, NULL, desc}
#define PARAM_REAL(n, off, start, lo, hi, unit, desc) \
    {n, {0}, FMU_REAL, FMU_PARAMETER, off, start, NULL, lo, hi, 0, unit, desc}
#define PARAM_REAL_OPEN(n, off, start, lo, hi, unit, desc) \
    {n, {0}, FMU_REAL, FMU_PARAMETER, off, start, NULL, lo, hi, 1, unit, desc}
#define PARAM_REALS(n, off, starts, lo, hi, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_PARAMETER, off, 0, starts, lo, hi, 0, unit, desc}
#define INPUT_REAL(n, off, unit, desc) \
    {n, {0}, FMU_REAL, FMU_INPUT, off, 0, NULL, -INFINITY, INFINITY, 0, unit, desc}
#define INPUT_INT(n, off, start, lo, desc) \
    {n, {0}, FMU_INTEGER, FMU_INPUT, off, start, NULL, lo, INT32_MAX, 0, NULL, desc}
#define INPUT_MSG(n, off)                                                         \
    {n, {GL_MAX_CONNECTORS}, FMU_INTEGER, FMU_INPUT, off, 0, NULL, INT32_MIN, INT32_MAX, 0, \
     NULL, "message word arriving on each connector this step; 0 = none"}
#define OUTPUT_INT(n, off, desc, ...) \
    {n, {__VA_ARGS__}, FMU_INTEGER, FMU_OUTPUT, off, 0, NULL, -INFINITY, INFINITY, 0, NULL, desc}
#define OUTPUT_REAL(n, off, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_OUTPUT, off, 0, NULL, -INFINITY, INFINITY, 0, unit, desc}
#define OUTPUT_MSG(n, off) \
    OUTPUT_INT(n, off, "message word to send on each connector; 0 = none", GL_MAX_CONNECTORS)
#define LOCAL_REAL(n, off, unit, desc, ...) \
    {n, {__VA_ARGS__}, FMU_REAL, FMU_LOCAL, off, 0, NULL, -INFINITY, INFINITY, 0, unit, desc}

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
