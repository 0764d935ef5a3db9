/* ph_motor: per-step actuator control on ODE hinge motors.
 * Velocity mode sets the motor speed (clipped to the maximum); position mode
 * is a P controller on the angle error, the shortest way round on endless
 * joints, clipped to the limits on limited ones, and a brake (zero speed at
 * full torque) inside the brake band. USSR's PID had a never-integrating I
 * term, so a P law is what it actually ran (sim_host/README.md). Two USSR
 * quirks are profile switches: bang-bang set-points on limited joints and
 * the overshoot guard. */
#include "physics/ph_internal.h"

#include "common/sh_math.h"

static double ph_motor_command(const ph_world *w, int m, int j)
{
    const mt_joint *jt = &mt_get(w->model->mod[m].type)->joint[j];
    const ph_act *a = &w->mod[m].act[j];
    if (a->mode == PH_MODE_VELOCITY)
        return sh_clamp(a->value, -jt->max_vel, jt->max_vel);
    double angle = w->mod[m].angle[j], err;
    if (jt->limited)
        err = sh_clamp(a->value, jt->lo, jt->hi) - angle;
    else
        err = sh_wrap_pi(a->value - angle);
    /* USSR's set-point control (AtronRolePlayerPrimitive rotateToNotUnlimited,
     * MTRANRolePlayer goToAngles): full speed toward the target every step,
     * no dead band; an error of exactly 0 turns negative, as there. */
    if (jt->limited && w->prof.bang_bang)
        return err > 0 ? jt->max_vel : -jt->max_vel;
    if (fabs(err) < jt->brake_band)
        return 0.0;
    return sh_clamp(jt->kp * err, -jt->max_vel, jt->max_vel);
}

/* On limited joints the motor never drives past a stop within the next
 * step; ODE's stops only push back after crossing (0.6 deg at 6 s/rev). */
static double ph_motor_speed(const ph_world *w, int m, int j)
{
    const mt_joint *jt = &mt_get(w->model->mod[m].type)->joint[j];
    double v = ph_motor_command(w, m, j);
    if (!jt->limited)
        return v;
    double angle = w->mod[m].angle[j], dt = w->prof.dt;
    v = sh_clamp(v, (jt->lo - angle) / dt, (jt->hi - angle) / dt);
    return sh_clamp(v, -jt->max_vel, jt->max_vel);
}

/* USSR's overshoot guard (JMERotationalActuator.setDesiredVelocity): when
 * the hinge turns faster than commanded, or against the command, the motor
 * is told zero speed at the guard torque instead (15 N m ATRON, 8 M-TRAN). */
static void ph_motor_guard(const ph_world *w, dJointID h, int m, double *v,
                           double *fmax)
{
    double g = w->prof.guard_torque[w->model->mod[m].type];
    if (g <= 0)
        return;
    double rate = dJointGetHingeAngleRate(h);
    if (fabs(rate) > fabs(*v) || (rate != 0 && (rate > 0) != (*v > 0))) {
        *v = 0;
        *fmax = g;
    }
}

void ph_motor_apply(ph_world *w)
{
    for (int m = 0; m < w->model->n_mod; m++) {
        const mt_type *t = mt_get(w->model->mod[m].type);
        for (int j = 0; j < t->n_joint; j++) {
            dJointID h = w->mod[m].hinge[j];
            if (!h)
                continue; /* both sides in one rigid body: locked */
            double v = ph_motor_speed(w, m, j), fmax = t->joint[j].max_torque;
            ph_motor_guard(w, h, m, &v, &fmax);
            dJointSetHingeParam(h, dParamVel, v);
            dJointSetHingeParam(h, dParamFMax, fmax);
        }
    }
}

/* Accumulates ODE's (-pi, pi] hinge angle into a turn-counting angle; a
 * joint moves far less than pi per step, so the shortest difference is
 * right. ODE's zero is where the hinge was (re)created, so only differences
 * are used. */
void ph_motor_track(ph_world *w)
{
    for (int m = 0; m < w->model->n_mod; m++) {
        const mt_type *t = mt_get(w->model->mod[m].type);
        for (int j = 0; j < t->n_joint; j++) {
            dJointID h = w->mod[m].hinge[j];
            if (!h)
                continue;
            double raw = dJointGetHingeAngle(h);
            w->mod[m].angle[j] += sh_wrap_pi(raw - w->mod[m].raw_prev[j]);
            w->mod[m].raw_prev[j] = raw;
        }
    }
}
