/* gt_gait: scripted gaits for the physics-only mode: per-joint fixed
 * actions, gait tables (position set-points per time row) and seeded random
 * actions, read from a YAML file (format in robots/README.md). The parsed
 * gait is immutable; gt_run holds the changing part (random draws). */
#ifndef GT_GAIT_H
#define GT_GAIT_H

#include "common/sh_err.h"
#include "common/sh_rng.h"
#include "physics/ph_world.h"
#include "robot/rb_model.h"

#define GT_MAX_ROWS 16
#define GT_MAX_CHOICES 8

typedef enum {
    GT_POSITION,   /* hold an angle */
    GT_VELOCITY,   /* turn at a speed */
    GT_TABLE,      /* position set-point per row */
    GT_RANDOM_ACT, /* per period: stop (pose) / cw / ccw at full speed */
    GT_RANDOM_DEG  /* per period: one position set-point from a list */
} gt_kind;

typedef enum { GT_ACT_STOP, GT_ACT_CW, GT_ACT_CCW } gt_act;

typedef struct {
    gt_kind kind;
    double value;            /* rad or rad/s */
    int n;                   /* rows or choices */
    double v[GT_MAX_ROWS];   /* table rows (rad), choices (rad or gt_act) */
} gt_entry;

typedef struct {
    char name[64];
    double period;   /* s */
    uint64_t seed;
    int n_mod;
    gt_entry entry[RB_MAX_MODULES][MT_MAX_JOINTS];
} gt_gait;

typedef struct {
    sh_rng rng;
    long period_index;
    double draw[RB_MAX_MODULES][MT_MAX_JOINTS]; /* current random choice */
} gt_run;

/* Parses a gait file against a model (module names resolve to indices).
 * Returns a heap gait or NULL with err set. */
gt_gait *gt_gait_load(const char *file, const rb_model *m, sh_err *err);
void gt_gait_free(gt_gait *g);

/* seed_override 0 keeps the file's seed. */
void gt_run_init(gt_run *r, const gt_gait *g, uint64_t seed_override);
/* Sets every actuator's command for time t (s since the gait started). */
void gt_apply(const gt_gait *g, gt_run *r, ph_world *w, double t);

#endif
