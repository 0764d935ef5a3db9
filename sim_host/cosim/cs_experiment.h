/* cs_experiment: what a co-simulation run does, read from an experiment
 * file (YAML, documented in sim_host/cosim/README.md, "Experiment files").  An
 * experiment is immutable once loaded; the command line may override its
 * robot, FMU, length and seed. */
#ifndef CS_EXPERIMENT_H
#define CS_EXPERIMENT_H

#include "common/sh_err.h"
#include "cosim/cs_bus.h"

#define CS_MAX_PARAMS 16
#define CS_MAX_EVENTS 64
#define CS_NAME_MAX 64

typedef struct {
    char name[CS_NAME_MAX];
    double value;
    int line;                   /* in the experiment file; 0: command line */
} cs_param;

typedef enum {
    CS_EV_FAULT, CS_EV_REACTIVATE, CS_EV_LINKS, CS_EV_CONNECT, CS_EV_DISCONNECT, CS_EV_RECONFIGURE,
    CS_EV_SEQUENCE
} cs_event_kind;

typedef struct {
    cs_event_kind kind;
    int iteration;              /* applied at the start of this iteration */
    char module[CS_NAME_MAX];   /* fault, reactivate, connect, disconnect */
    int connector;              /* connect, disconnect: "module.connector" */
    double angle;               /* fault: rad the module is stopped at */
    cs_links links;             /* links */
    char robot[512];            /* reconfigure: the robot file it becomes */
    char sequence[512];         /* sequence: the reconfiguration it carries out */
    int line;
} cs_event;

/* stop_on_fall: false, true (our fall test: ph_world_health's tilt test, for
 * robots with endless joints upside down, cs_falls_ours), or authors
 * (the robot file's falls: test, cs_falls.h). */
typedef enum { CS_STOP_NONE, CS_STOP_TILT, CS_STOP_AUTHORS } cs_stop;

typedef struct {
    char file[512];
    char name[CS_NAME_MAX];
    /* Paths as the host opens them: relative to the experiment file's
     * folder when given in it (cs_path.h), as given on the command line. */
    char robot[512], fmu[512], profile[CS_NAME_MAX];
    int robot_line, fmu_line;  /* where the experiment names them, or 0 */
    double period;         /* T, s */
    double comm_step;      /* s, a whole number of physics steps */
    int comm_step_line, profile_line, period_line; /* where they were given, or 0 */
    int iterations;
    int horizontal_reward; /* 1: distance in the ground plane; 0: 3-D */
    cs_stop stop_on_fall;  /* which fall test ends the trial, if any */
    double poses_every;    /* s between POSES samples; 0 = none */
    cs_links links;
    int n_params;
    cs_param params[CS_MAX_PARAMS];
    int n_events;
    cs_event events[CS_MAX_EVENTS];
} cs_experiment;

/* Defaults: the paper's ATRON settings (T 7 s), 0.05 s steps, 20
 * iterations, horizontal reward, perfect links, no events. */
void cs_experiment_defaults(cs_experiment *e);
int cs_experiment_load(const char *file, cs_experiment *e, sh_err *err);
/* The same from the file's text (text NULL: read the file). */
int cs_experiment_load_text(const char *file, const char *text, cs_experiment *e, sh_err *err);
/* The reward is the distance of one period divided by the period, so the
 * period must hold a whole number of communication steps.  Checked once the
 * profile is known (its dt decides comm_step first). */
int cs_experiment_check_period(const cs_experiment *e, sh_err *err);
/* The file `path` the experiment names at `line` (0: the command line's)
 * failed to load with *err: if it is missing, the message then starts with
 * the experiment's file:line, so the user sees which line named it.
 * Returns -1. */
int cs_experiment_blame(const cs_experiment *e, int line, const char *path, const char *what,
                        sh_err *err);

#endif
