/* ap_run: the physics-only run: build a world, hold the pose for the
 * robot's settle time, then drive it with a scripted gait for a duration,
 * as fast as the machine allows, and report the centre-of-mass velocity. */
#ifndef AP_RUN_H
#define AP_RUN_H

#include <stdint.h>
#include <stdio.h>

#include "gait/gt_gait.h"
#include "physics/ph_profile.h"
#include "robot/rb_model.h"

typedef struct {
    double duration;   /* s of gait after settling */
    uint64_t seed;     /* 0 = the gait file's seed */
    FILE *trace;       /* CSV of t and COM every 0.1 s, or NULL */
} ap_run_opts;

typedef struct {
    double com0[3], com1[3]; /* COM when the gait starts and at the end */
    double speed;            /* horizontal COM displacement / duration, m/s */
    double vel[3];           /* (com1 - com0) / duration, m/s */
    long steps;              /* physics steps incl. settling */
    double wall;             /* s of wall-clock time */
    int health;              /* PH_HEALTH_* bits seen at the end */
    double max_latch_gap;    /* m, worst latch drift sampled every 0.1 s */
    double pairs_per_step;   /* touching geom pairs, mean over the gait */
    double contacts_per_step; /* contact joints, mean over the gait */
    char error[300];         /* the ODE error that ended the run early, or "" */
} ap_run_result;

int ap_run_physics(const rb_model *m, const ph_profile *p, const gt_gait *g,
                   const ap_run_opts *o, ap_run_result *res, sh_err *err);

/* Monotonic wall clock, s. */
double sh_wall_time(void);
/* CPU seconds of this process: on a busy machine a step's cost, where wall
 * time also counts the waits for a core. */
double sh_cpu_time(void);

#endif
