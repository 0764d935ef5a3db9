/* rc_exec: carries out a reconfiguration sequence in the physics, step by
 * step, while the world runs.  The caller steps the world and calls
 * rc_exec_tick after every communication step; the executor drives the
 * modules the sequence names (and its `hold` list) in position mode, sends
 * connect and release commands to the latches, which engage and release as
 * simulated (ph_conn.c), and checks each step's outcome: a turn must reach
 * its angle while it keeps moving, a connect_all must make its expected
 * latches, a release must open.  At the end the world's connection graph is compared with the
 * sequence's target and the feet must be on the ground.  Nothing here
 * allocates; one rc_exec per run. */
#ifndef RC_EXEC_H
#define RC_EXEC_H

#include <stdbool.h>

#include "physics/ph_world.h"
#include "reconf/rc_sequence.h"

typedef enum {
    RC_RUNNING,   /* nothing new */
    RC_STEP_DONE, /* a step finished; msg says what it did */
    RC_DONE,      /* the last step finished and the target is met; msg */
    RC_FAILED     /* a step or the final check failed; msg says which and why */
} rc_status;

/* A foot touches the ground when its centre is at most this high: an ATRON
 * resting on its equator has its centre 0.0577 m up, on a pole 0.042 m. */
#define RC_FOOT_HEIGHT 0.07
/* A turn is done within this of its target angle. */
#define RC_TURN_TOL 0.05 /* rad, 2.9 deg */
/* A turn is blocked when no turning module has come this much closer to
 * its angle for RC_STALL_S. USSR's overshoot guard makes the hinges stop
 * and go every few steps (a 180 deg turn then takes 4.7-5.9 s, not 3.0),
 * so progress, not the full-speed time, tells a blocked hinge. */
#define RC_STALL_RAD 0.02 /* rad, 1.1 deg */
#define RC_STALL_S 1.0

typedef struct {
    const rc_sequence *seq;
    int step;                   /* current step */
    bool started;               /* the current step's commands are out */
    bool over;                  /* done or failed: nothing is driven */
    bool refused;               /* the current release found no latch */
    double t0, t_step;          /* world time at the start / of this step */
    double deadline;            /* world time a latch or wait step ends; the
                                   latest a turn may end */
    double t_moved;             /* a turn's last progress (RC_STALL_RAD) */
    double left_rad;            /* a turn's summed error at that time */
    bool driven[RB_MAX_MODULES];
    double hold_rad[RB_MAX_MODULES]; /* the angle a driven module is held at */
    char msg[1536];
} rc_exec;

/* Takes over the sequence's modules: each goes to its nearest home angle. */
void rc_exec_start(rc_exec *x, const rc_sequence *s, ph_world *w);
rc_status rc_exec_tick(rc_exec *x, ph_world *w);
/* Whether the sequence drives this module now (its controller's commands
 * are not applied and it does not learn). */
bool rc_exec_drives(const rc_exec *x, int mod);
/* Started and neither done nor failed. */
bool rc_exec_active(const rc_exec *x);
/* Seconds since rc_exec_start. */
double rc_exec_elapsed(const rc_exec *x, const ph_world *w);

#endif
