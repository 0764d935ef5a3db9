/* cs_run: one co-simulation trial.  One FMU instance per module, stepped
 * together with the ODE world at a fixed communication step; messages and
 * the reward travel over the cs_bus; everything is logged.
 *
 * Per communication step, at time t:
 *   1. inputs: each module's reward (if the broadcast reached it), the
 *      messages waiting at its connectors, its joint angle;
 *   2. fmi2DoStep(t, h) on every live instance;
 *   3. outputs: actuator commands to the world, messages routed to the
 *      module attached at each connector now, learner state on iteration
 *      change;
 *   4. the world takes h / dt physics steps;
 *   5. at an iteration boundary the host computes the reward (distance the
 *      centre of mass moved in the last T, divided by T) and broadcasts it;
 *      scheduled events of the experiment apply;
 *   6. the bus delivers what is due at t + h.
 * An instance that returns fmi2Error or fmi2Fatal is a failed module: its
 * actuators stop, it sends nothing, and the run goes on. */
#ifndef CS_RUN_H
#define CS_RUN_H

#include <stdbool.h>
#include <stdint.h>

#include "common/sh_err.h"
#include "cosim/cs_experiment.h"
#include "cosim/cs_folder.h" /* CS_PATH_MAX */

typedef enum {
    CS_OUTCOME_COMPLETED = 0,
    CS_OUTCOME_FELL,
    CS_OUTCOME_PHYSICS_FAILURE,
    CS_OUTCOME_INTERRUPTED
} cs_outcome;

typedef struct {
    const cs_experiment *exp;   /* robot and fmu paths are taken from it */
    uint64_t seed;
    const char *out_dir;        /* run.lcmlog and summary.json go here */
    bool overwrite;             /* replace an earlier run's results there */
    bool progress;              /* a progress line on stderr */
    volatile int *interrupt;    /* set to nonzero (by a signal) to stop */
    /* Called after each iteration with its number (from 1) and velocity. */
    void (*on_iteration)(void *ctx, int iteration, double sim_s, double velocity);
    void *ctx;
} cs_opts;

typedef struct {
    cs_outcome outcome;
    int iterations;             /* completed */
    double mean_velocity_first, mean_velocity_last; /* m/s, first and last tenth */
    double wall_s, sim_s;
    double physics_wall_s;      /* of wall_s, inside the ODE steps */
    int failed_modules;
    int physics_glitches;       /* short over-speed episodes (ph_world.h) */
    char detail[300];           /* why the trial ended early, or "" */
} cs_result;

const char *cs_outcome_name(cs_outcome o);
int cs_run(const cs_opts *o, cs_result *r, sh_err *err);

#endif
