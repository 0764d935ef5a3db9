#include "gl_atron_actions.h"

/* Wrap to (-pi, pi] without libm (the core builds freestanding).  Deltas
 * between two steps are small; a large one (a long step, or a restored
 * state) first loses its whole turns in one go, so the work is bounded.
 * The turns fit an int32: |a| <= 2 GL_ATRON_MAX_ANGLE, 3.2e8 turns. */
static gl_real wrap_pi(gl_real a)
{
    if (a > GL_TWO_PI || a < -GL_TWO_PI)
        a -= GL_TWO_PI * (gl_real)(int32_t)(a / GL_TWO_PI);
    while (a > GL_PI)
        a -= GL_TWO_PI;
    while (a <= -GL_PI)
        a += GL_TWO_PI;
    return a;
}

/* Nearest multiple of 2 pi. */
static gl_real nearest_turn(gl_real a)
{
    gl_real turns = a / GL_TWO_PI;
    int32_t n = (int32_t)(turns + (turns >= 0 ? (gl_real)0.5 : (gl_real)-0.5));
    return (gl_real)n * GL_TWO_PI;
}

static bool tracked(gl_real a)
{
    return gl_finite(a) && a <= GL_ATRON_MAX_ANGLE && a >= -GL_ATRON_MAX_ANGLE;
}

int gl_atron_rhythm_check(const gl_atron_rhythm *r, const char **what)
{
    if (!tracked(r->last_angle) || !tracked(r->unwrapped) || !tracked(r->origin))
        *what = "rhythm: a joint angle is not finite or beyond the tracked range";
    else if (r->given_up > 1)
        *what = "rhythm: given-up flag is not 0 or 1";
    else
        return 0;
    return -1;
}

void gl_atron_rhythm_init(gl_atron_rhythm *r, gl_real angle)
{
    *r = (gl_atron_rhythm){0};
    r->last_angle = angle;
    r->unwrapped = angle;
    r->origin = nearest_turn(angle);
}

void gl_atron_rhythm_begin(gl_atron_rhythm *r)
{
    r->origin = nearest_turn(r->unwrapped);
    r->given_up = 0;
}

gl_real gl_atron_progress(const gl_atron_rhythm *r, int direction)
{
    return (gl_real)direction * (r->unwrapped - r->origin) / GL_TWO_PI;
}

static gl_command hold(gl_real angle)
{
    return (gl_command){GL_MODE_POSITION, angle};
}

gl_command gl_atron_command(gl_atron_rhythm *r, gl_atron_action action,
                            gl_real angle, gl_real phase, gl_real speed)
{
    r->unwrapped += wrap_pi(angle - r->last_angle);
    r->last_angle = angle;
    if (action == GL_ATRON_HOME_STOP)
        return hold(0);

    int dir = action == GL_ATRON_LEFT_ROTATE ? 1 : -1;
    gl_real progress = gl_atron_progress(r, dir);
    if (progress < phase - GL_ATRON_LAG)
        r->given_up = 1;
    if (r->given_up || progress >= 1)
        return hold(0);
    if (progress > phase + GL_ATRON_LEAD)
        return (gl_command){GL_MODE_VELOCITY, 0};
    return (gl_command){GL_MODE_VELOCITY, (gl_real)dir * speed};
}
