/* The world's health (ph_world.h).  The explosion test's limit ("a body
 * faster than the profile's explode_speed, or 10x that in rad/s"): a speed
 * exactly at the limit is not over it, one just above is; and a NaN in any
 * body is seen.  One free module without
 * gravity or damping keeps the velocity the test gives it, bit for bit
 * (checked), so the speed sits on the limit for as long as the test says. */
#include <criterion/criterion.h>
#include <math.h>

#include "physics/ph_internal.h"
#include "tp_util.h"

TestSuite(speed_limit);

static ph_world *floating(rb_model **m, ph_profile *p)
{
    sh_err err;
    *m = tp_load_text("name: one\nmodules:\n  - {name: a, type: atron, pos: [0, 3, 0]}\n", &err,
                      NULL, 0);
    cr_assert_not_null(*m, "%s", err.msg);
    *p = *ph_profile_find("ussr");
    p->gravity = 0;
    p->linear_damping = 1;
    return tp_world(*m, p);
}

/* Every body moving at v m/s along x for three holds; the bodies' speed
 * must still be v exactly after each step.  The world's health after. */
static int held_at(double v, int *glitches)
{
    rb_model *m;
    ph_profile p;
    ph_world *w = floating(&m, &p);
    for (int i = 0; i < w->n_body; i++)
        dBodySetLinearVel(w->body[i], v, 0, 0);
    int steps = (int)lround(3 * PH_EXPLODE_HOLD / p.dt);
    for (int s = 0; s < steps; s++) {
        cr_assert_eq(ph_world_step(w, 1), 0);
        for (int i = 0; i < w->n_body; i++) {
            const dReal *lv = dBodyGetLinearVel(w->body[i]);
            cr_assert(lv[0] == v && lv[1] == 0 && lv[2] == 0,
                      "body %d at step %d moves at (%.17g, %g, %g), not (%g, 0, 0)", i, s, lv[0],
                      lv[1], lv[2], v);
        }
    }
    int health = ph_world_health(w);
    *glitches = ph_world_glitches(w);
    ph_world_destroy(w);
    rb_model_free(m);
    return health;
}

Test(speed_limit, at_the_limit_is_not_over_it)
{
    double lim = ph_profile_find("ussr")->explode_speed;
    cr_assert_eq(lim * lim, 400.0, "the test's tie needs an exact square (20 m/s)");
    int glitches;
    cr_expect_eq(held_at(lim, &glitches) & PH_HEALTH_EXPLODED, 0,
                 "held exactly at explode_speed is no explosion");
    cr_expect_eq(glitches, 0);
    cr_expect_neq(held_at(nextafter(lim, 100), &glitches) & PH_HEALTH_EXPLODED, 0,
                  "the next double above explode_speed, held, is an explosion");
}

/* The bodies' largest |w|^2 one step after each is set spinning at w0
 * rad/s about z, in a world whose limit is lim (the limit moves nothing). */
static double spin_once(double w0, double lim, int *glitches)
{
    rb_model *m;
    ph_profile p;
    ph_world *w = floating(&m, &p);
    w->prof.explode_speed = lim;
    for (int i = 0; i < w->n_body; i++)
        dBodySetAngularVel(w->body[i], 0, 0, w0);
    cr_assert_eq(ph_world_step(w, 1), 0);
    double most = 0;
    for (int i = 0; i < w->n_body; i++) {
        const dReal *a = dBodyGetAngularVel(w->body[i]);
        double as = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
        most = as > most ? as : most;
        dBodySetAngularVel(w->body[i], 0, 0, 0);
    }
    cr_assert_eq(ph_world_step(w, 1), 0);
    *glitches = ph_world_glitches(w);
    ph_world_destroy(w);
    rb_model_free(m);
    return most;
}

/* ODE does not keep a spin bit for bit, so the tie is found: the spin a
 * step leaves, and a limit whose 100 lim^2 is exactly its |w|^2.  One step
 * at the limit is no episode; one just over it is a glitch. */
Test(speed_limit, spinning_at_ten_times_the_limit_is_not_over_it)
{
    int glitches;
    double lim = 0;
    for (double w0 = 200; lim == 0 && w0 < 201; w0 += 0.125) {
        double as = spin_once(w0, 1e4, &glitches);
        for (double l = nextafter(sqrt(as / 100), 0), k = 0; lim == 0 && k < 3; k++, l = nextafter(l, 1e9))
            if (100.0 * l * l == as && spin_once(w0, l, &glitches) == as)
                lim = l;
        if (lim != 0) {
            cr_expect_eq(glitches, 0, "|w|^2 = 100 lim^2 (w0 %.3f rad/s, lim %.17g) is not over", w0, lim);
            spin_once(w0, nextafter(lim, 0), &glitches);
            cr_expect_eq(glitches, 1, "a limit one double lower makes the same spin a glitch");
        }
    }
    cr_assert_neq(lim, 0, "no spin from 200 to 201 rad/s gave an exact tie");
}

/* ph_world.h: PH_HEALTH_NAN for a NaN in any body, the first one included. */
Test(speed_limit, a_nan_in_any_body_is_seen)
{
    rb_model *m;
    ph_profile p;
    ph_world *w = floating(&m, &p);
    cr_assert_eq(ph_world_health(w) & PH_HEALTH_NAN, 0);
    for (int i = 0; i < w->n_body; i++) {
        dBodySetLinearVel(w->body[i], NAN, 0, 0);
        cr_expect_neq(ph_world_health(w) & PH_HEALTH_NAN, 0, "body %d of %d", i, w->n_body);
        dBodySetLinearVel(w->body[i], 0, 0, 0);
    }
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Glitches after one step with every body moving at `speed` along `axis`
 * (its spin in rad/s if `spin`, else its velocity), then one still step. */
static int glitches_along(int axis, double speed, int spin)
{
    rb_model *m;
    ph_profile p;
    ph_world *w = floating(&m, &p);
    dReal u[3] = {0, 0, 0};
    u[axis] = speed;
    for (int i = 0; i < w->n_body; i++)
        spin ? dBodySetAngularVel(w->body[i], u[0], u[1], u[2])
             : dBodySetLinearVel(w->body[i], u[0], u[1], u[2]);
    cr_assert_eq(ph_world_step(w, 1), 0);
    for (int i = 0; i < w->n_body; i++) {
        dBodySetAngularVel(w->body[i], 0, 0, 0);
        dBodySetLinearVel(w->body[i], 0, 0, 0);
    }
    cr_assert_eq(ph_world_step(w, 1), 0);
    int glitches = ph_world_glitches(w);
    ph_world_destroy(w);
    rb_model_free(m);
    return glitches;
}

/* The limit is on the speed whatever its direction: along x, y or z, twice
 * the limit (twice 10x it for a spin) is one glitch, half of it none. */
Test(speed_limit, the_limit_holds_along_every_axis)
{
    double lim = ph_profile_find("ussr")->explode_speed;
    for (int axis = 0; axis < 3; axis++) {
        cr_expect_eq(glitches_along(axis, 2 * lim, 0), 1, "axis %d: a velocity of 2x the limit", axis);
        cr_expect_eq(glitches_along(axis, 0.5 * lim, 0), 0, "axis %d: a velocity of half the limit", axis);
        cr_expect_eq(glitches_along(axis, 20 * lim, 1), 1, "axis %d: a spin of 2x 10x the limit", axis);
        cr_expect_eq(glitches_along(axis, 5 * lim, 1), 0, "axis %d: a spin of half 10x the limit", axis);
    }
}
