/* cs_falls: the fall watch of a run, next to ph_world_health's tilt test.
 *  - The authors' fall test of the robot file (rb_falls): sampled every
 *    `every` s of trial time, counted cumulatively, the verdict "fell" once
 *    the count exceeds `more_than` (MTRANLearningSimulation.java:84-104).
 *  - Upside down, for every robot: the mean up axis (ph_world_up_tilt) past
 *    CS_UPSIDE_DEG for CS_UPSIDE_HOLD_S, until it is back under for as long.
 *    Its time and episodes go into summary.json, its start and end into the
 *    log; it never ends a trial.
 * Nothing here allocates. */
#ifndef CS_FALLS_H
#define CS_FALLS_H

#include <jansson.h>
#include <stdint.h>

#include "cosim/cs_bus.h"
#include "physics/ph_world.h"
#include "robot/rb_model.h"

/* 120 deg: the whole robot over on its back, not on its side (90). 3 s: the
 * crawler's normal rolling stays far below (sim_host/cosim/README.md,
 * "Falls"), and no passing swing of a gait lasts that long. */
#define CS_UPSIDE_DEG 120.0
#define CS_UPSIDE_HOLD_S 3.0

typedef struct {
    rb_falls rule;
    char module[RB_NAME_MAX];
    int64_t next_sample_us;
    int count;               /* samples the authors' test counted */
    int64_t fell_us;         /* when the count first exceeded more_than, or -1 */
    int64_t tilt_fell_us;    /* when our tilt test first saw the robot fallen, or -1 */
    int64_t over_since_us;   /* the tilt went past the limit (or, upside down, back under), or -1 */
    int upside;              /* upside down now (held) */
    int64_t upside_from_us;  /* start of the current episode */
    int episodes;
    int64_t upside_us;       /* upside-down time of ended episodes */
    double max_tilt;         /* rad */
    int endless;             /* a module's joint turns endlessly (ATRON) */
} cs_falls;

void cs_falls_init(cs_falls *f, const rb_model *m);
/* After a communication step ending at now_us with the world's health;
 * logs the events. Returns 1 in the step the authors' verdict becomes
 * "fell", else 0. */
int cs_falls_watch(cs_falls *f, const ph_world *w, int health, cs_bus *bus, int64_t now_us,
                   int log_tilt_fall);
/* Our fall test, the one stop_on_fall: true ends a trial on: the tilt test
 * (health's PH_HEALTH_FALLEN), but for a robot with a joint that turns
 * endlessly (ATRON) upside down as the watch above holds it: a hemisphere
 * turned half round points its up axis down in the normal gait, so the
 * mean up axis is past 60 deg within seconds (the crawler: 1.9 s). */
int cs_falls_ours(const cs_falls *f, int health);
/* Adds the summary.json members to obj, counting an episode still open at
 * end_us; -1 if out of memory. */
int cs_falls_summary(const cs_falls *f, int64_t end_us, json_t *obj);

#endif
