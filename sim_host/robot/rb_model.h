/* rb_model: the immutable robot model. A robot file is parsed, placed on the
 * ground, validated and compiled once into this structure; worlds are then
 * built from it and never change it (MuJoCo's mjModel / mjData split).
 * The file format is documented in robots/README.md. */
#ifndef RB_MODEL_H
#define RB_MODEL_H

#include "common/sh_err.h"
#include "module/mt_poly.h"
#include "module/mt_types.h"

#define RB_NAME_MAX 32
#define RB_MAX_MODULES 512
/* Module positions, lattice units: far beyond any robot, and small enough
 * that the geometry checks stay exact. */
#define RB_MAX_POS 10000

typedef struct {
    char name[RB_NAME_MAX];
    mt_id type;
    int line;                   /* robot-file line of this module's entry */
    double pos[3];              /* world position of the module frame, m */
    double R[9];                /* world rotation of the module frame */
    double pose[MT_MAX_JOINTS]; /* home joint angles, rad */
} rb_module;

typedef struct {
    int mod[2]; /* mod[0] is the male side */
    int con[2];
    int line;
} rb_link;

/* The authors' own fall test of a robot (MTRANLearningSimulation.java:84-104):
 * every `every` s, a sample where module `mod`'s part 0 is below `value` m
 * (RB_FALL_BELOW) or its jME bank angle is above `value` rad
 * (RB_FALL_BANK_ABOVE) counts one; the count is cumulative and the verdict
 * is "fell" once it exceeds `more_than`. */
typedef enum { RB_FALL_NONE, RB_FALL_BELOW, RB_FALL_BANK_ABOVE } rb_fall_kind;

typedef struct {
    rb_fall_kind kind;
    int mod;
    double value, every;
    int more_than;
} rb_falls;

typedef struct {
    char file[512];             /* longer paths are refused, not cut */
    char name[64];
    int n_mod, n_link;
    rb_module mod[RB_MAX_MODULES];
    rb_link link[RB_MAX_MODULES * 4];
    double settle;      /* s the world holds the pose before time 0 */
    double up[3];       /* the robot's up as built, unit (default world up) */
    rb_falls falls;     /* kind RB_FALL_NONE: the robot file gives none */
    /* Shape polytopes in part frames, shared by all modules of a type. */
    mt_poly poly[MT_COUNT][MT_MAX_PARTS][MT_MAX_SHAPES];
} rb_model;

/* Reads, places, validates and compiles a robot file. On error returns -1
 * with "file:line: what (fix: ...)" in err and *out == NULL. */
int rb_model_load(const char *file, rb_model **out, sh_err *err);
/* The same from a robot file's text (one recorded in a run log); `name`
 * stands for the file in messages. */
int rb_model_load_text(const char *name, const char *text, rb_model **out, sh_err *err);
void rb_model_free(rb_model *m);

/* Module index by name, or -1. */
int rb_model_find(const rb_model *m, const char *name);
/* World pose of a module part as built (all joint angles zero). */
void rb_model_part_pose(const rb_model *m, int mod, int part, double pos[3],
                        double R[9]);
/* World position and outward normal of a connector as built. */
void rb_model_conn_world(const rb_model *m, int mod, int con, double pos[3],
                         double normal[3]);
/* Total mass of the robot, kg. */
double rb_model_mass(const rb_model *m);

#endif
