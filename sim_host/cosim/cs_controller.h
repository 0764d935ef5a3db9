/* cs_controller: one module's controller FMU instance and the mapping of
 * the host's signals onto its variables (controller_fmu/README.md).
 *
 * Two families are recognised by their variables: a controller with an
 * `angle` input drives joint 0 through `mode`/`command` (AtronBasic); one
 * with `actuators` drives joint k through `mode[k+1]`/`command[k+1]` and
 * gets the module's pose as `pose[k+1]` (the gait tables, and the CPGs,
 * which have no `rows` and log `kept`, `param[k,p]` and `phase`).  Variables are
 * looked up once; stepping only moves numbers. */
#ifndef CS_CONTROLLER_H
#define CS_CONTROLLER_H

#include <stdbool.h>

#include "cosim/cs_bus.h"
#include "cosim/cs_experiment.h"
#include "fmu/fi_fmu.h"
#include "robot/rb_model.h"

#define CS_MAX_JOINTS 4
#define CS_MAX_CHOICES 32
#define CS_MAX_Q 256

typedef struct {
    char name[32]; /* the module's (RB_NAME_MAX), for the watchdog's messages */
    int module;
    fi_inst *inst;
    const fi_api *api;
    fmi2Component c;
    bool reads_angle;
    int n_act, n_conn;
    fmi2ValueReference vr_reward, vr_reward_count, vr_angle, vr_iteration;
    fmi2ValueReference vr_msg_in[CS_MAX_CONNECTORS], vr_msg_out[CS_MAX_CONNECTORS];
    fmi2ValueReference vr_mode[CS_MAX_JOINTS], vr_command[CS_MAX_JOINTS];
    int n_choice, n_q;
    fmi2ValueReference vr_choice[CS_MAX_CHOICES], vr_q[CS_MAX_Q];
    int32_t iteration;
    bool failed;
} cs_controller;

typedef struct {
    int module_id;
    uint64_t seed;
    int n_conn, n_joint;
    const double *pose;     /* n_joint home angles, rad */
    const cs_experiment *exp;
    const char *type_name;  /* module type, as in robot files */
    const char *robot_file; /* where the module is declared, for messages */
    int robot_line;
} cs_controller_setup;

/* Instantiates, sets parameters (identity, seed, period, connectors, pose,
 * then the experiment's controller parameters) and initialises at t = 0. */
int cs_controller_open(cs_controller *c, const fi_fmu *f, const char *name,
                       const cs_controller_setup *s, sh_err *err);
void cs_controller_close(cs_controller *c);
/* One controller per module of the robot, from one FMU and seed, as a run
 * and its replay open them: *out gets an array of m->n_mod, to be freed by
 * cs_controllers_close even when opening failed part way (-1, with the
 * message naming the file at fault). */
int cs_controllers_open(cs_controller **out, const fi_fmu *f, const rb_model *m,
                        const cs_experiment *e, uint64_t seed, sh_err *err);
/* Closes the opened ones of n controllers and frees the array (NULL: none). */
void cs_controllers_close(cs_controller *ctl, int n);

/* Inputs for the coming step; messages[c] = 0 where none arrived; the
 * reward of iteration *reward_iteration goes in as reward_count = it + 1. */
fmi2Status cs_controller_inputs(cs_controller *c, const int32_t *reward_iteration,
                                const double *reward, double angle, const int32_t *messages);
fmi2Status cs_controller_step(cs_controller *c, double t, double h);
/* Outputs after a step: per actuator mode and target, per connector the
 * word to send, and the current iteration. */
fmi2Status cs_controller_outputs(cs_controller *c, fmi2Integer *mode, fmi2Real *command,
                                 fmi2Integer *msg_out);
/* Learner state for the log: chosen actions or entries, value estimates. */
fmi2Status cs_controller_state(cs_controller *c, int16_t *choices, double *q);

#endif
