/* cs_run_internal: the mutable data of one trial, shared by the files of
 * the run: cs_run.c (set-up and the loop), cs_events.c (the experiment's
 * events) and cs_summary.c (summary.json). */
#ifndef CS_RUN_INTERNAL_H
#define CS_RUN_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "cosim/cs_bus.h"
#include "cosim/cs_controller.h"
#include "cosim/cs_falls.h"
#include "cosim/cs_folder.h"
#include "cosim/cs_record.h"
#include "cosim/cs_run.h"
#include "fmu/fi_fmu.h"
#include "physics/ph_profile.h"
#include "physics/ph_world.h"
#include "reconf/rc_exec.h"
#include "robot/rb_model.h"

/* Mutable data of a run; the model, profile, FMU and experiment are the
 * immutable inputs it is built from. */
typedef struct {
    const cs_experiment *exp;
    rb_model *model;
    const ph_profile *profile;
    fi_fmu *fmu;
    ph_world *world;
    int glitches_before;        /* of the worlds a reconfiguration replaced */
    cs_bus *bus;
    cs_controller *ctl;
    int n;
    int *faulted;          /* the experiment holds this module still */
    double *fault_angle;
    double *velocity;      /* per completed iteration, m/s */
    float *angles;
    /* COMMANDS: every module's actuator commands, packed (module i's from
     * cmd_at[i]); logged at a step where one changed, and at the first */
    int32_t *cmd_mode;
    double *cmd;
    int *cmd_at, n_cmd;
    bool cmd_changed;
    double (*pose_pos)[3], (*pose_quat)[4], *pose_joint; /* POSES buffers */
    int8_t *n_parts, *n_joints;
    rb_model *targets[CS_MAX_EVENTS]; /* reconfigure events: the robot each becomes */
    rc_sequence *seqs[CS_MAX_EVENTS];  /* sequence events: the motion each carries out */
    rc_exec reconf;                    /* the sequence running, if any */
    int (*latch)[CS_MAX_CONNECTORS];   /* peer module*8+connector of each male end, or -1 */
    int n_reconf;                      /* sequences started, and how each ended */
    struct { int iteration; rc_status end; double duration_s; } reconfs[CS_MAX_EVENTS];
    double com_prev[3];
    int64_t h_us;
    int64_t now_us;        /* the end of the last communication step */
    cs_falls falls;
    int substeps;
    cs_folder folder;           /* the output folder, locked, and its files' paths */
    cs_file_record robot_rec, exp_rec;  /* what the log records of the inputs */
    char fmu_rec[4096], fmu_sha256[CS_SHA256_HEX];
} cs_trial;

/* cs_events.c.  Before the run: every event names modules, connectors,
 * robots and sequences that exist, at an iteration that comes. */
int cs_events_check(cs_trial *r, sh_err *err);
/* At the boundary that starts `iteration`: its events apply. */
int cs_events_apply(cs_trial *r, int iteration, int64_t now, sh_err *err);
/* After each communication step: a running sequence moves on. */
void cs_events_tick_sequence(cs_trial *r, int64_t now);
/* A reward taken while a sequence runs is marked in the log. */
void cs_events_mark_reward(cs_trial *r, int64_t now, int iteration);

/* cs_summary.c.  Before the run: every string summary.json will hold is
 * one it can hold. */
int cs_summary_strings_ok(const cs_trial *r, sh_err *err);
/* summary.json, atomically (written as .part, then renamed). */
int cs_summary_write(const cs_trial *r, const cs_opts *o, const cs_result *res, sh_err *err);

#endif
