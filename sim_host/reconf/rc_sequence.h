/* rc_sequence: a self-reconfiguration sequence, read from its own YAML file
 * (format: robots/sequences/README.md), in the vocabulary of the authors'
 * script (SkillLearner.selfReconfigure): modules turn their hemispheres,
 * connect all their free male connectors, release one connector, wait.
 * Module names are resolved against the robot the sequence runs on, so a
 * sequence is checked before the run, with the line of every mistake. */
#ifndef RC_SEQUENCE_H
#define RC_SEQUENCE_H

#include <stdbool.h>

#include "common/sh_err.h"
#include "robot/rb_model.h"

#define RC_MAX_STEPS 64
#define RC_MAX_TURNS 16
#define RC_MAX_EXPECT 8
#define RC_MAX_TARGET 64
#define RC_MAX_FEET 16

typedef enum { RC_TURN, RC_CONNECT_ALL, RC_RELEASE, RC_WAIT } rc_kind;

typedef struct {
    int mod[2], con[2]; /* male side first */
    int line;
} rc_link;

typedef struct {
    rc_kind kind;
    int line;
    int n_turn;                 /* turn: these modules at once */
    int turn_mod[RC_MAX_TURNS];
    double turn_rad[RC_MAX_TURNS]; /* joint angle change, signed (sense) */
    int mod, con;               /* connect_all: mod; release: mod.con */
    int n_expect;               /* connect_all: the latches it must make */
    rc_link expect[RC_MAX_EXPECT];
    double wait_s;              /* wait */
} rc_step;

typedef struct {
    char file[512];
    char name[64];
    char robot[512];            /* the robot file it was planned for */
    int n_step;
    rc_step step[RC_MAX_STEPS];
    int n_target;               /* the connection graph at the end */
    rc_link target[RC_MAX_TARGET];
    int n_feet;                 /* modules that must touch the ground */
    int feet[RC_MAX_FEET];
    int n_hold;                 /* modules held at home, not learning, */
    int hold[RB_MAX_MODULES];   /* though no step names them */
} rc_sequence;

/* Reads and checks the file against the robot model m (module names,
 * connector indices, male sides).  Error: "file:line: what (fix: ...)". */
int rc_sequence_load(const char *file, const rb_model *m, rc_sequence *s, sh_err *err);
/* Whether the sequence drives module `mod` (holds, turns, latches or
 * releases it), as rc_exec_start takes them over. */
bool rc_sequence_drives(const rc_sequence *s, int mod);
/* Seconds the sequence takes at the least: its waits and its turns at the
 * joints' full speed (latching and slowing down only add to it). */
double rc_sequence_min_s(const rc_sequence *s, const rb_model *m);

#endif
