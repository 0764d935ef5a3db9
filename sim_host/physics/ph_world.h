/* ph_world: the mutable simulation built from an immutable rb_model and a
 * ph_profile: ODE bodies, hinge motors, connector latches and the contact
 * world. This is the API the co-simulation host drives:
 *   create -> per communication step: set commands, step N times, read
 *   angles / COM / poses / connection graph, check health -> destroy.
 * Stepping never allocates beyond ODE's own reused arenas. */
#ifndef PH_WORLD_H
#define PH_WORLD_H

#include "common/sh_err.h"
#include "physics/ph_profile.h"
#include "robot/rb_model.h"

typedef struct ph_world ph_world;

typedef enum {
    PH_MODE_VELOCITY = 0, /* value: rad/s, clipped to the motor maximum */
    PH_MODE_POSITION = 1  /* value: target angle, rad; brake when there */
} ph_mode;

typedef enum {
    PH_CONN_FREE,
    PH_CONN_CONNECTING,    /* aligning, latches after MT_CONNECT_TIME */
    PH_CONN_CONNECTED,
    PH_CONN_DISCONNECTING  /* still holds until MT_DISCONNECT_TIME */
} ph_conn_state;

/* Health bits (0 = healthy).  PH_HEALTH_FAILED: the trial cannot go on. */
enum { PH_HEALTH_NAN = 1, PH_HEALTH_EXPLODED = 2, PH_HEALTH_FALLEN = 4, PH_HEALTH_ODE_ERROR = 8 };
#define PH_HEALTH_FAILED (PH_HEALTH_NAN | PH_HEALTH_EXPLODED | PH_HEALTH_ODE_ERROR)
#define PH_EXPLODE_HOLD 0.05 /* s */

/* Builds the world; initial commands hold every joint at its pose angle. */
ph_world *ph_world_create(const rb_model *m, const ph_profile *p, sh_err *err);
void ph_world_destroy(ph_world *w);

void ph_world_set_command(ph_world *w, int mod, int joint, ph_mode mode,
                          double value);
/* n physics steps.  Returns -1 if ODE raised an error or assertion in one
 * (ph_guard_internal.h): the world is then broken, ph_world_error says why, its
 * health has PH_HEALTH_ODE_ERROR and every later step returns -1 at once.
 * The only safe use of a broken world is ph_world_destroy. */
int ph_world_step(ph_world *w, int n);
/* The ODE error that broke the world, or NULL. */
const char *ph_world_error(const ph_world *w);

double ph_world_time(const ph_world *w);
const ph_profile *ph_world_profile(const ph_world *w);
const rb_model *ph_world_model(const ph_world *w);
/* Joint angle, rad: unwrapped (counts turns) on endless joints. */
double ph_world_joint_angle(const ph_world *w, int mod, int joint);
/* Mass-weighted centre of mass of the whole robot, world frame. */
void ph_world_com(const ph_world *w, double out[3]);
/* Module frame pose (the frame of part 0 moved back to the module origin). */
void ph_world_module_pose(const ph_world *w, int mod, double pos[3], double R[9]);
void ph_world_part_pose(const ph_world *w, int mod, int part, double pos[3],
                        double R[9]);
/* World position and outward normal of a connector now. */
void ph_world_conn_world(const ph_world *w, int mod, int con, double pos[3],
                         double normal[3]);

/* Connector commands; only the male side acts. They return 0 when the
 * command was accepted and -1 with a reason in err otherwise. */
int ph_world_connect(ph_world *w, int mod, int con, sh_err *err);
int ph_world_disconnect(ph_world *w, int mod, int con, sh_err *err);
ph_conn_state ph_world_conn_state(const ph_world *w, int mod, int con);
/* 1 and the peer if module mod connector con is latched right now. */
int ph_world_attached(const ph_world *w, int mod, int con, int *peer_mod,
                      int *peer_con);
int ph_world_n_connections(const ph_world *w);

/* Largest change, since latching, of the distance between the two
 * connection points of any latch (m): the drift of fixed joints; 0 for
 * merged bodies. */
double ph_world_max_latch_gap(const ph_world *w);

/* Angle, rad, between the vertical and the robot's up axis (rb_model up,
 * as built) turned by the robot's rotation since the build (the best fit
 * of its parts' positions and up axes): 0 upright, pi upside down. Not the
 * fallen test's mean up axis (ph_world_health). */
double ph_world_up_tilt(const ph_world *w);

/* PH_HEALTH_* bits for NaN, exploding velocities (a body faster than the
 * profile's explode_speed, or 10x that in rad/s, for PH_EXPLODE_HOLD s),
 * robot fallen over, ODE error. */
int ph_world_health(const ph_world *w);
/* Over-speed episodes that ended within the hold: solver glitches. */
int ph_world_glitches(const ph_world *w);
/* Geom pairs that touched and the contact joints made for them, summed
 * over every step so far: what the solver's contact rows scale with. */
void ph_world_contact_count(const ph_world *w, long *pairs, long *contacts);

/* The world's whole mutable state as plain bytes (physics/ph_state.c): a
 * state saved from a world restores into any world built from the same
 * model and profile (with the same latches), which then steps exactly as
 * the saved one did (tests/physics/test_state.c).  restore checks the bytes
 * first and changes nothing when it returns -1 (the reason in err). */
size_t ph_world_state_size(const ph_world *w);
/* Not const: a body whose orientation ODE cannot be given back exactly is
 * first snapped by an ulp or two (physics/ph_state.c, why). */
void ph_world_state_save(ph_world *w, void *buf);
/* 0 if the bytes would restore into this world, else -1 with the reason. */
int ph_world_state_check(const ph_world *w, const void *buf, size_t n, sh_err *err);
int ph_world_state_restore(ph_world *w, const void *buf, size_t n, sh_err *err);

#endif
