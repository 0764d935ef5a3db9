/* rb_internal: the steps of rb_model_load (robot/rb_load.c), one file each,
 * shared by the robot/ files only. */
#ifndef RB_INTERNAL_H
#define RB_INTERNAL_H

#include "robot/rb_model.h"

/* Initial connections must meet within this (the lattice is exact for ATRON;
 * M-TRAN's USSR block offset 0.0375 m is off its 0.07 m lattice by 2.5 mm). */
#define RB_LINK_TOL 0.006
/* Shapes of different modules may touch but not interpenetrate deeper. */
#define RB_OVERLAP_TOL 0.001

int rb_parse(const char *file, const char *text, rb_model *m, sh_err *err); /* text NULL: read file */
int rb_check(rb_model *m, sh_err *err);
/* Deepest interpenetration (m) between two modules' shapes, 0 if apart. */
double rb_overlap_depth(const rb_model *m, int a, int b);

#endif
