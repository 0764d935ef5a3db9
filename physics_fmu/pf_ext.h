/* pf_ext: the physics FMU's part outside its model data: the robot model
 * and profile read from the FMU's resources folder at instantiation, and
 * the ODE world built from them (sim_host/physics, sim_host/robot). */
#ifndef PF_EXT_H
#define PF_EXT_H

#include "fmu_model.h"
#include "physics/ph_world.h"

typedef struct {
    rb_model *model;
    const ph_profile *profile;
    ph_world *world;
} pf_ext;

/* The hooks of fmu_model.ext; start builds the world afresh and lets the
 * robot settle holding its pose (the robot file's settle), as sim_host
 * does before time 0, then calls pf_started. */
extern const fmu_ext pf_ext_hooks;

/* pf_physics.c: the model's state after the world (re)started. */
int pf_started(void *data, const pf_ext *x, char *msg, size_t len);

#endif
