/* The basic strategy's ATRON actions, executed in rhythm with the iteration.
 *
 * HomeStop drives the centre joint to its home angle (0) and holds it.
 * RightRotate turns one revolution clockwise (negative joint angle),
 * LeftRotate one counter-clockwise (positive), phase-locked to the
 * iteration so that every module is back home when the iteration ends:
 * the module turns at `speed` while its progress (revolutions done) is at
 * most GL_ATRON_LEAD ahead of the iteration's phase t/T, pauses when it is
 * further ahead, and holds home once the revolution is complete.  A module
 * more than GL_ATRON_LAG behind (blocked, or started late) gives up and
 * returns home, so one stuck leg cannot desynchronise the next iteration.
 * This follows the rotateSync rule of the authors' USSR controller. */
#ifndef GL_ATRON_ACTIONS_H
#define GL_ATRON_ACTIONS_H

#include "gl_actuator.h"

typedef enum {
    GL_ATRON_HOME_STOP = 0,
    GL_ATRON_RIGHT_ROTATE = 1,
    GL_ATRON_LEFT_ROTATE = 2,
    GL_ATRON_N_ACTIONS = 3
} gl_atron_action;

#define GL_ATRON_LEAD ((gl_real)0.125)
#define GL_ATRON_LAG  ((gl_real)0.25)

typedef struct {
    gl_real last_angle;   /* rad, as measured (any wrapping) */
    gl_real unwrapped;    /* rad, continuous since start */
    gl_real origin;       /* rad, home turn the current revolution starts from */
    uint8_t given_up;     /* 1 once the module fell too far behind */
} gl_atron_rhythm;

/* Largest joint angle magnitude the rhythm tracks, rad (about 160 million
 * turns): beyond it, turn counting would overflow. */
#define GL_ATRON_MAX_ANGLE ((gl_real)1e9)

/* Checks a rhythm's state (e.g. restored from a saved copy); 0, or -1 with
 * the fault in *what. */
int gl_atron_rhythm_check(const gl_atron_rhythm *r, const char **what);
void gl_atron_rhythm_init(gl_atron_rhythm *r, gl_real angle);
/* Call at every iteration boundary, before the first command of it. */
void gl_atron_rhythm_begin(gl_atron_rhythm *r);
/* Command for the current step; `angle` is the measured joint angle and
 * `phase` the elapsed fraction t/T of the iteration. */
gl_command gl_atron_command(gl_atron_rhythm *r, gl_atron_action action,
                            gl_real angle, gl_real phase, gl_real speed);
/* Revolutions turned in `direction` (+1/-1) since the iteration began. */
gl_real gl_atron_progress(const gl_atron_rhythm *r, int direction);

#endif
