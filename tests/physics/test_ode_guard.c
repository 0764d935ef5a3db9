/* ODE's own errors (ph_guard): an internal assertion inside a step must
 * break only that world, never abort the process; other worlds go on. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "physics/ph_internal.h"
#include "tp_util.h"

/* Under LeakSanitizer: the job records of the interrupted step are lost
 * with its stack (80 bytes per broken world, ph_guard_internal.h); nothing else of a
 * broken world may leak. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:PreallocateJobInfos\n";
}

/* A NaN angular velocity makes ODE's dxNormalize4 assertion fire in the
 * next step (its default handler aborts the process). */
static void poison(ph_world *w)
{
    dBodySetAngularVel(w->body[0], NAN, 0, 0);
}

Test(ode_guard, assertion_in_a_step_breaks_only_that_world)
{
    rb_model *m = tp_load("robots/atron-snake7.yaml");
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    ph_world *bad = tp_world(m, p), *good = tp_world(m, p);
    cr_assert_eq(ph_world_step(bad, 10), 0);
    cr_assert_null(ph_world_error(bad));
    poison(bad);
    cr_assert_eq(ph_world_step(bad, 10), -1, "the poisoned step did not fail");
    const char *why = ph_world_error(bad);
    cr_assert_not_null(why);
    cr_expect(strstr(why, "ODE error") && strstr(why, "dxNormalize4"), "message: %s", why);
    cr_expect(ph_world_health(bad) & PH_HEALTH_ODE_ERROR);
    double t = ph_world_time(bad);
    cr_expect_eq(ph_world_step(bad, 5), -1, "a broken world must refuse to step");
    cr_expect_eq(ph_world_time(bad), t);
    /* The other world (and ODE's handlers outside a step) are unaffected. */
    cr_expect_eq(ph_world_step(good, 100), 0);
    cr_expect_eq(ph_world_health(good) & PH_HEALTH_FAILED, 0);
    ph_world_destroy(bad);
    ph_world_destroy(good);
    rb_model_free(m);
}

Test(ode_guard, many_broken_worlds_in_one_process)
{
    /* A sweep worker lives through many failed trials. */
    rb_model *m = tp_load("robots/atron-snake7.yaml");
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    for (int i = 0; i < 50; i++) {
        ph_world *w = tp_world(m, p);
        poison(w);
        cr_assert_eq(ph_world_step(w, 3), -1, "trial %d", i);
        ph_world_destroy(w);
    }
    ph_world *w = tp_world(m, p);
    cr_expect_eq(ph_world_step(w, 100), 0);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Sets every body of the world flying sideways at v m/s (0: stops it). */
static void fling(ph_world *w, double v)
{
    for (int i = 0; i < w->n_body; i++)
        dBodySetLinearVel(w->body[i], v, 0, 0);
}

/* ODE's exact solver now and then spins one M-TRAN block for a step or two
 * and the state recovers (sim_host/README.md, "Solver glitches"): such a
 * short burst of speed is a glitch, counted; only one held for
 * PH_EXPLODE_HOLD is an explosion. One module floats without gravity or
 * damping, so its speed lasts exactly as long as the test sets it. */
Test(ode_guard, short_burst_is_a_glitch_held_speed_an_explosion)
{
    sh_err err;
    rb_model *m = tp_load_text("name: one\nmodules:\n"
                               "  - {name: a, type: mtran, pos: [0, 3, 0]}\n",
                               &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_profile p = *ph_profile_find("ussr-mtran");
    p.gravity = 0;
    p.linear_damping = 1;
    ph_world *w = tp_world(m, &p);
    fling(w, 25); /* over the 20 m/s limit */
    ph_world_step(w, 2);
    fling(w, 0);
    ph_world_step(w, 20);
    cr_expect_eq(ph_world_health(w), 0, "two steps over the limit are no explosion");
    cr_expect_eq(ph_world_glitches(w), 1);
    fling(w, 25);
    int steps = 0;
    while (!(ph_world_health(w) & PH_HEALTH_EXPLODED) && steps < 100)
        steps += ph_world_step(w, 1) == 0;
    cr_log_info("a held speed is an explosion after %.3f s", steps * p.dt);
    /* seen after the first step, then held for PH_EXPLODE_HOLD */
    cr_expect_eq(steps, 1 + (int)lround(PH_EXPLODE_HOLD / p.dt));
    fling(w, 0);
    ph_world_step(w, 1);
    cr_expect_eq(ph_world_glitches(w), 1, "an explosion is no glitch");
    ph_world_destroy(w);
    rb_model_free(m);
}
