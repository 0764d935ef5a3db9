/* rc_frozen: a frozen basic-strategy gait after a reconfiguration, in the
 * physics, for the fault ablation of Fig. 3 (tools/reconf/ablation.py).
 *
 * The robot settles, the sequence runs (sim_host/reconf, as in a Fig. 3
 * trial), and then every module plays one fixed action of the atron_basic
 * controller (0 HomeStop, 1 RightRotate, 2 LeftRotate: the greedy action
 * of its learned Q values) through the rhythm code the FMU runs
 * (controller_fmu/learner/gl_atron_actions.c), in 0.05 s communication
 * steps and 7 s iterations; optionally one module is held at an angle as
 * the experiment's fault event holds it (position mode, that angle).  No
 * learning and no exploration: what a fault costs the gait, not the learner.
 *
 * Usage: rc_frozen ROBOT SEQUENCE PROFILE ACTIONS WARMUP ITERATIONS [MODULE DEG]
 *   ACTIONS: one digit per module in file order, e.g. 21102200
 * Prints the mean horizontal velocity (m/s) over ITERATIONS iterations after
 * WARMUP iterations.  Exit 1 with a message on a bad argument, a failed
 * sequence or a physics failure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_atron_actions.h"
#include "physics/ph_world.h"
#include "robot/rb_model.h"
#include "reconf/rc_exec.h"
#include "reconf/rc_sequence.h"

#define COMM_STEP 0.05 /* s, the Fig. 3 experiments' */
#define PERIOD 7.0     /* s, T */
#define SPEED 1.047    /* rad/s, atron_basic's default */
#define MAX_ITER 1000
#define SEQ_LIMIT_S 60.0

static int fail(const char *what, const char *detail)
{
    fprintf(stderr, "rc_frozen: error: %s%s\n", what, detail ? detail : "");
    return 1;
}

static int comm_steps(const ph_profile *p) { return (int)lround(COMM_STEP / p->dt); }

/* Runs the sequence from rest; 0 when it reached its target. */
static int reconfigure(ph_world *w, const ph_profile *p, const rc_sequence *s, char *msg,
                       size_t len)
{
    static rc_exec x;
    rc_exec_start(&x, s, w);
    rc_status st = RC_RUNNING;
    while (rc_exec_active(&x) && rc_exec_elapsed(&x, w) < SEQ_LIMIT_S) {
        if (ph_world_step(w, comm_steps(p)))
            break;
        st = rc_exec_tick(&x, w);
    }
    snprintf(msg, len, "%s", x.msg);
    return st == RC_DONE ? 0 : -1;
}

int main(int argc, char **argv)
{
    if (argc != 7 && argc != 9)
        return fail("usage: rc_frozen ROBOT SEQUENCE PROFILE ACTIONS WARMUP ITERATIONS "
                    "[MODULE DEG]", NULL);
    sh_err err;
    rb_model *m;
    if (rb_model_load(argv[1], &m, &err))
        return fail(err.msg, NULL);
    const ph_profile *p = ph_profile_find(argv[3]);
    if (!p)
        return fail("unknown profile ", argv[3]);
    const char *acts = argv[4];
    if ((int)strlen(acts) != m->n_mod || strspn(acts, "012") != strlen(acts))
        return fail("ACTIONS needs one digit 0, 1 or 2 per module of the robot: ", acts);
    int warm = atoi(argv[5]), iters = atoi(argv[6]);
    if (warm < 0 || iters < 1 || warm + iters > MAX_ITER)
        return fail("WARMUP >= 0 and ITERATIONS >= 1, at most 1000 in all", NULL);
    int fault = -1;
    double fault_rad = 0;
    if (argc == 9) {
        fault = rb_model_find(m, argv[7]);
        if (fault < 0)
            return fail("no such module: ", argv[7]);
        fault_rad = atof(argv[8]) * 0.017453292519943295; /* deg -> rad */
    }
    static rc_sequence s;
    if (rc_sequence_load(argv[2], m, &s, &err))
        return fail(err.msg, NULL);
    ph_world *w = ph_world_create(m, p, &err);
    if (!w)
        return fail(err.msg, NULL);
    ph_world_step(w, (int)lround(m->settle / p->dt));
    char msg[1536];
    if (reconfigure(w, p, &s, msg, sizeof msg))
        return fail("the sequence did not reach its target: ", msg);

    static gl_atron_rhythm rh[RB_MAX_MODULES];
    for (int i = 0; i < m->n_mod; i++)
        gl_atron_rhythm_init(&rh[i], (gl_real)ph_world_joint_angle(w, i, 0));
    int per = (int)lround(PERIOD / COMM_STEP);
    double com0[3], com1[3], sum = 0;
    for (int k = 0; k < warm + iters; k++) {
        ph_world_com(w, com0);
        for (int i = 0; i < m->n_mod; i++)
            gl_atron_rhythm_begin(&rh[i]);
        for (int j = 0; j < per; j++) {
            for (int i = 0; i < m->n_mod; i++) {
                if (i == fault) {
                    ph_world_set_command(w, i, 0, PH_MODE_POSITION, fault_rad);
                    continue;
                }
                gl_command c = gl_atron_command(&rh[i], (gl_atron_action)(acts[i] - '0'),
                                                (gl_real)ph_world_joint_angle(w, i, 0),
                                                (gl_real)j / (gl_real)per, (gl_real)SPEED);
                ph_world_set_command(w, i, 0,
                                     c.mode == GL_MODE_POSITION ? PH_MODE_POSITION
                                                                : PH_MODE_VELOCITY,
                                     (double)c.target);
            }
            if (ph_world_step(w, comm_steps(p)) || (ph_world_health(w) & PH_HEALTH_FAILED))
                return fail("the physics failed: ", ph_world_error(w));
        }
        ph_world_com(w, com1);
        if (k >= warm)
            sum += hypot(com1[0] - com0[0], com1[2] - com0[2]) / PERIOD;
    }
    printf("%.9g\n", sum / iters);
    ph_world_destroy(w);
    rb_model_free(m);
    return 0;
}
