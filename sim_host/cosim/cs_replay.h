/* cs_replay: drive a run's controllers from its log, without physics.
 *
 * Every input a controller saw is in the log (INPUT: rewards and messages
 * as they arrived; JOINTS: the angles it was given), and so is what it
 * produced (NEIGHBOUR: the words it sent; COMMANDS: its actuator commands;
 * LEARNER: its choices and value estimates at each new iteration).  Replay instantiates the FMUs as the
 * run did (RUN_INFO), feeds the recorded inputs step by step and compares
 * every recorded output.  The first difference is reported with its time,
 * module and variable: this is how a changed controller is regression-
 * tested against an old run. */
#ifndef CS_REPLAY_H
#define CS_REPLAY_H

#include <stdbool.h>

#include "common/sh_err.h"
#include "cosim/cs_experiment.h"

typedef struct {
    const char *log;
    const char *fmu;           /* NULL: the FMU the run used */
    const char *experiment;    /* NULL: the run's experiment file */
    int n_set;                 /* controller parameters to change */
    cs_param set[CS_MAX_PARAMS];
} cs_replay_opts;

typedef struct {
    bool diverged;
    double time;               /* s */
    int module;
    char module_name[64];
    char variable[64];
    char detail[256];          /* "replay X, log Y" */
    long steps, states_checked, messages_checked;
    long commands_checked;     /* a module's commands at a step */
    char sources[1200];        /* where the robot, experiment and FMU came from */
    char note[600];            /* "" or: --fmu is not the run's FMU */
} cs_replay_result;

int cs_replay(const cs_replay_opts *o, cs_replay_result *r, sh_err *err);

#endif
