/* ATRON actions against a kinematic joint: rhythm, direction, home. */
#include <criterion/criterion.h>
#include <math.h>

#include "gl_atron_actions.h"

#define PI 3.14159265358979323846
#define SPEED 1.047
#define T 7.0
#define DT 0.01

typedef struct {
    double angle; /* unwrapped truth */
} joint;

/* Velocity mode moves at the commanded speed (clipped); position mode
 * goes the shortest way to the target at full speed, as the host will. */
static void move(joint *j, gl_command c)
{
    double v;
    if (c.mode == GL_MODE_VELOCITY) {
        v = fmax(-SPEED, fmin(SPEED, c.target));
    } else {
        double err = remainder(c.target - j->angle, 2 * PI);
        v = fmax(-SPEED, fmin(SPEED, err / DT));
    }
    j->angle += v * DT;
}

static double wrapped(double a)
{
    return remainder(a, 2 * PI);
}

static double run(gl_atron_rhythm *r, joint *j, gl_atron_action a, double *max_ahead)
{
    gl_atron_rhythm_begin(r);
    double start = j->angle;
    for (int k = 0; k < (int)(T / DT); k++) {
        double phase = (k + 1) * DT / T;
        gl_command c = gl_atron_command(r, a, wrapped(j->angle), phase, SPEED);
        move(j, c);
        if (max_ahead) {
            int dir = a == GL_ATRON_LEFT_ROTATE ? 1 : -1;
            double ahead = dir * (j->angle - start) / (2 * PI) - phase;
            *max_ahead = fmax(*max_ahead, ahead);
        }
    }
    return j->angle - start;
}

Test(atron_actions, rotations_turn_one_revolution_and_end_home)
{
    for (int a = GL_ATRON_RIGHT_ROTATE; a <= GL_ATRON_LEFT_ROTATE; a++) {
        joint j = {0};
        gl_atron_rhythm r;
        gl_atron_rhythm_init(&r, 0);
        double ahead = -1;
        for (int it = 0; it < 3; it++) {
            double turned = run(&r, &j, (gl_atron_action)a, &ahead);
            double want = a == GL_ATRON_LEFT_ROTATE ? 2 * PI : -2 * PI;
            cr_assert(fabs(turned - want) < 0.02, "action %d iteration %d turned %.3f rad", a, it, turned);
            cr_assert(fabs(wrapped(j.angle)) < 0.02, "home at the end of the iteration");
        }
        cr_assert(ahead <= GL_ATRON_LEAD + 0.01, "never more than the lead ahead of the phase: %.3f", ahead);
    }
}

Test(atron_actions, home_stop_returns_home_the_short_way)
{
    joint j = {.angle = 1.0};
    gl_atron_rhythm r;
    gl_atron_rhythm_init(&r, 1.0);
    double turned = run(&r, &j, GL_ATRON_HOME_STOP, NULL);
    cr_assert(fabs(turned + 1.0) < 0.02, "turned %.3f, expected -1", turned);
}

Test(atron_actions, a_blocked_module_gives_up_and_asks_for_home)
{
    gl_atron_rhythm r;
    gl_atron_rhythm_init(&r, 0);
    gl_atron_rhythm_begin(&r);
    gl_command c = gl_atron_command(&r, GL_ATRON_LEFT_ROTATE, 0, 0.1, SPEED);
    cr_assert_eq(c.mode, GL_MODE_VELOCITY);
    c = gl_atron_command(&r, GL_ATRON_LEFT_ROTATE, 0, 0.3, SPEED);
    cr_assert_eq(c.mode, GL_MODE_POSITION);
    cr_assert_eq(c.target, 0);
    cr_assert(r.given_up);
}

Test(atron_actions, progress_survives_angle_wrapping)
{
    gl_atron_rhythm r;
    gl_atron_rhythm_init(&r, 3.0);
    gl_atron_rhythm_begin(&r); /* nearest home turn to 3.0 rad is 0 */
    gl_atron_command(&r, GL_ATRON_LEFT_ROTATE, 3.1, 0.5, SPEED);
    gl_atron_command(&r, GL_ATRON_LEFT_ROTATE, -3.1, 0.5, SPEED); /* crossed +pi */
    cr_assert_float_eq(gl_atron_progress(&r, 1), (2 * PI - 3.1) / (2 * PI), 1e-9);
}
