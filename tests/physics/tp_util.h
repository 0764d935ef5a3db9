/* tp_util: helpers shared by the physics tests: load robots from files or
 * inline YAML, build worlds, step by seconds. */
#ifndef TP_UTIL_H
#define TP_UTIL_H

#include "physics/ph_world.h"
#include "robot/rb_model.h"

/* Loads a model or fails the test with the loader's message. */
rb_model *tp_load(const char *file);
/* Writes YAML text to a fresh temp file and loads it; *err gets the
 * message, returns NULL when the file is invalid. */
rb_model *tp_load_text(const char *yaml, sh_err *err, char *path_out, int n);
ph_world *tp_world(const rb_model *m, const ph_profile *p);
void tp_run(ph_world *w, double seconds);
/* Distance between a latched pair's connection points, m. */
double tp_conn_gap(const ph_world *w, int mod, int con, int pmod, int pcon);
/* Angle between a male normal and the reversed female normal, rad. */
double tp_conn_misalign(const ph_world *w, int mod, int con, int pmod, int pcon);

#endif
