/* The fall watch's rules at their boundaries (cs_falls.h,
 * sim_host/cosim/README.md "Falls"), with the world held still so that only the rule
 * decides: the authors' test samples its module every `every` seconds from
 * t = every on, and its verdict is "fell" at the first sample that makes
 * the count more than `more_than` (not "as many as"); the robot is upside
 * down when its up axis is more than CS_UPSIDE_DEG from vertical for
 * CS_UPSIDE_HOLD_S, and upright again after as long back under. */
#include <criterion/criterion.h>
#include <ode/ode.h>
#include <stdio.h>

#include "common/sh_math.h"
#include "cosim/cs_falls.h"
#include "physics/ph_internal.h"
#include "tc_util.h"
#include "tp_util.h"

TestSuite(fall_rules, .init = tc_bus_open, .fini = tc_bus_close);

/* One module whose first block is always below the test's height (10 m):
 * every sample counts. */
static rb_model *counting_robot(double every, int more_than)
{
    char text[512];
    snprintf(text, sizeof text,
             "name: low\nmodules:\n  - {name: a, type: mtran, pos: [0, 0, 0], rot: [[z, 90]]}\n"
             "falls: {module: a, below_m: 10, every: %g, more_than: %d}\n", every, more_than);
    sh_err err;
    rb_model *m = tp_load_text(text, &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    return m;
}

/* Watches at communication steps of 10 ms up to `until_us`, the world not
 * stepped; returns the time of the verdict, or -1. */
static int64_t watch_until(cs_falls *f, ph_world *w, int64_t *now, int64_t until_us)
{
    int64_t verdict = -1;
    while (*now < until_us) {
        *now += 10000;
        if (cs_falls_watch(f, w, ph_world_health(w), tc_bus, *now, 0)) {
            cr_expect_eq(verdict, -1, "a second verdict at %lld us", (long long)*now);
            verdict = *now;
        }
    }
    return verdict;
}

Test(fall_rules, the_authors_test_samples_every_period_from_the_first)
{
    rb_model *m = counting_robot(0.5, 3);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch_until(&f, w, &now, 490000);
    cr_expect_eq(f.count, 0, "no sample before t = every: %d", f.count);
    watch_until(&f, w, &now, 500000);
    cr_expect_eq(f.count, 1, "the first sample is at t = every: %d", f.count);
    watch_until(&f, w, &now, 990000);
    cr_expect_eq(f.count, 1, "%d", f.count);
    watch_until(&f, w, &now, 1000000);
    cr_expect_eq(f.count, 2, "%d", f.count);
    watch_until(&f, w, &now, 5000000);
    cr_expect_eq(f.count, 10, "one sample per 0.5 s over 5 s: %d", f.count);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(fall_rules, the_verdict_comes_when_the_count_is_more_than_the_limit)
{
    for (int more_than = 0; more_than <= 4; more_than++) {
        rb_model *m = counting_robot(0.25, more_than);
        ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
        cs_falls f;
        cs_falls_init(&f, m);
        int64_t now = 0;
        int64_t at = watch_until(&f, w, &now, 3000000);
        /* count more_than + 1 is reached at the (more_than + 1)-th sample */
        cr_expect_eq(at, (more_than + 1) * 250000, "more_than %d: fell at %lld us", more_than, (long long)at);
        cr_expect_eq(f.fell_us, at);
        ph_world_destroy(w);
        rb_model_free(m);
    }
}

/* Every body of the world turned by `deg` about the horizontal world axis
 * (x, 0, z) through the centre of mass (the world is not stepped afterwards). */
static void turn_about(ph_world *w, double x, double z, double deg)
{
    double c[3];
    ph_world_com(w, c);
    dMatrix3 T;
    dRFromAxisAndAngle(T, x, 0, z, deg * SH_PI / 180);
    for (int i = 0; i < w->n_body; i++) {
        const dReal *p = dBodyGetPosition(w->body[i]), *R = dBodyGetRotation(w->body[i]);
        dMatrix3 Rn;
        dMultiply0_333(Rn, T, R);
        double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        dBodySetRotation(w->body[i], Rn);
        dBodySetPosition(w->body[i], c[0] + T[0] * d[0] + T[1] * d[1] + T[2] * d[2],
                         c[1] + T[4] * d[0] + T[5] * d[1] + T[6] * d[2],
                         c[2] + T[8] * d[0] + T[9] * d[1] + T[10] * d[2]);
    }
}

static void turn(ph_world *w, double deg)
{
    turn_about(w, 1, 0, deg);
}

static ph_world *crawler_turned(rb_model **m, double deg)
{
    *m = tp_load("robots/atron-crawler.yaml");
    ph_world *w = tp_world(*m, ph_profile_find("ussr"));
    double before = ph_world_up_tilt(w) * 180 / SH_PI;
    cr_assert(before < 2, "setup: the crawler stands at %.2f deg", before);
    turn(w, deg);
    double after = ph_world_up_tilt(w) * 180 / SH_PI;
    cr_assert(fabs(after - deg) < 2, "setup: turned %.1f deg, tilt %.2f deg", deg, after);
    return w;
}

Test(fall_rules, upside_down_is_past_the_angle_held_for_the_hold)
{
    rb_model *m;
    ph_world *w = crawler_turned(&m, CS_UPSIDE_DEG + 3);
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch_until(&f, w, &now, 10000); /* over since 10 ms */
    int64_t hold = llround(CS_UPSIDE_HOLD_S * 1e6);
    watch_until(&f, w, &now, 10000 + hold - 10000);
    cr_expect_eq(f.episodes, 0, "upside down before the hold: at %lld us", (long long)now);
    watch_until(&f, w, &now, 10000 + hold);
    cr_expect_eq(f.episodes, 1, "upside down once held for %g s", CS_UPSIDE_HOLD_S);
    cr_expect_eq(f.upside_from_us, 10000, "since it crossed: %lld", (long long)f.upside_from_us);
    /* back upright: counted after as long again, the time upside down is
     * from crossing to crossing */
    turn(w, -(CS_UPSIDE_DEG + 3));
    int64_t back = now + 10000;
    watch_until(&f, w, &now, back + hold - 10000);
    cr_expect(f.upside, "still upside down before the hold");
    watch_until(&f, w, &now, back + hold);
    cr_expect(!f.upside, "upright again after the hold");
    cr_expect_eq(f.upside_us, back - 10000, "upside down %lld us", (long long)f.upside_us);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(fall_rules, just_under_the_angle_is_not_upside_down)
{
    rb_model *m;
    ph_world *w = crawler_turned(&m, CS_UPSIDE_DEG - 3);
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch_until(&f, w, &now, 10 * 1000000);
    cr_expect_eq(f.episodes, 0, "%.1f deg is not upside down", ph_world_up_tilt(w) * 180 / SH_PI);
    cr_expect(fabs(f.max_tilt * 180 / SH_PI - (CS_UPSIDE_DEG - 3)) < 2, "max tilt %.1f deg",
              f.max_tilt * 180 / SH_PI);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* A robot as it is built is upright, whatever its modules' own rotations:
 * the up axis is measured against the built pose (one module alone, where
 * the parts' positions say nothing and only their rotations count). */
Test(fall_rules, a_robot_as_built_is_upright)
{
    const char *rots[] = {"[[z, 30]]", "[[z, 60]]", "[[x, 30], [z, 20]]", "[[y, 70]]"};
    for (size_t i = 0; i < sizeof rots / sizeof rots[0]; i++) {
        char text[256];
        snprintf(text, sizeof text, "name: one\nmodules:\n  - {name: a, type: atron, pos: [0, 0, 0], rot: %s}\n",
                 rots[i]);
        sh_err err;
        rb_model *m = tp_load_text(text, &err, NULL, 0);
        cr_assert_not_null(m, "%s", err.msg);
        ph_world *w = ph_world_create(m, ph_profile_find("ussr"), &err);
        cr_assert_not_null(w, "%s", err.msg);
        double tilt = ph_world_up_tilt(w) * 180 / SH_PI;
        cr_expect(tilt < 0.01, "rot %s: built tilted %.3f deg", rots[i], tilt);
        ph_world_destroy(w);
        rb_model_free(m);
    }
}

/* ph_world.h: the tilt is the angle between the vertical and the robot's up
 * axis turned as the robot turned since the build; a rigid turn by deg about
 * any horizontal axis is a tilt of deg (180: upside down, pi). */
Test(fall_rules, a_turn_about_a_horizontal_axis_is_a_tilt_of_its_angle)
{
    const double axes[][2] = {{1, 0}, {0, 1}, {1, 1}}, degs[] = {10, 45, 90, 135, 180};
    for (size_t a = 0; a < sizeof axes / sizeof axes[0]; a++)
        for (size_t i = 0; i < sizeof degs / sizeof degs[0]; i++) {
            rb_model *m = tp_load("robots/atron-crawler.yaml");
            ph_world *w = tp_world(m, ph_profile_find("ussr"));
            turn_about(w, axes[a][0], axes[a][1], degs[i]);
            double tilt = ph_world_up_tilt(w) * 180 / SH_PI;
            cr_expect(fabs(tilt - degs[i]) < 1e-3, "turned %g deg about (%g, 0, %g): tilt %.6f deg", degs[i],
                      axes[a][0], axes[a][1], tilt);
            ph_world_destroy(w);
            rb_model_free(m);
        }
}
