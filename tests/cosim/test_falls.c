/* The fall watch (cs_falls.h) on real worlds: the authors' test counts a
 * scripted fall and its verdict comes after more_than samples; a rearing
 * caterpillar and resting walkers are no fall; a crawler turned over
 * onto its back is upside down, a standing one is not. */
#include <criterion/criterion.h>
#include <ode/ode.h>

#include "common/sh_math.h"
#include "cosim/cs_falls.h"
#include "gaitlearn_event_t.h"
#include "physics/ph_internal.h"
#include "tc_util.h"
#include "tp_util.h"

TestSuite(falls, .init = tc_bus_open, .fini = tc_bus_close);

/* Steps the world `seconds` in communication steps of 0.01 s, watching;
 * returns how many steps the authors' verdict became "fell" in, the time
 * of the last in *verdict_us (if given). */
static int watch_until(cs_falls *f, ph_world *w, double seconds, int64_t *now_us, int64_t *verdict_us)
{
    int verdicts = 0, steps = (int)lround(seconds / 0.01);
    int n = (int)lround(0.01 / ph_world_profile(w)->dt);
    for (int s = 0; s < steps; s++) {
        ph_world_step(w, n);
        *now_us += 10000;
        if (cs_falls_watch(f, w, ph_world_health(w), tc_bus, *now_us, 1)) {
            verdicts++;
            if (verdict_us)
                *verdict_us = *now_us;
        }
    }
    return verdicts;
}

static int watch(cs_falls *f, ph_world *w, double seconds, int64_t *now_us)
{
    return watch_until(f, w, seconds, now_us, NULL);
}

/* test_robots.c's tower (two M-TRAN modules stacked upright) with the
 * authors' kind of test on its top module: it stands, counting nothing,
 * then the lower module folds its joints to (-90, +90) deg and it falls onto its
 * side: module b's first block drops from 172 mm to 79 mm, below the
 * test's 0.1 m, counted every 0.5 s, "fell" once after more than 3. On its side is not upside down. */
Test(falls, authors_test_counts_a_scripted_fall)
{
    sh_err err;
    rb_model *m = tp_load_text(
        "name: tower\nmodules:\n"
        "  - {name: a, type: mtran, pos: [0, 0, 0], rot: [[z, 90]]}\n"
        "  - {name: b, type: mtran, pos: [0, 2, 0], rot: [[z, 90]]}\n"
        "connections:\n  - [b.0, a.3]\n"
        "falls: {module: b, below_m: 0.1, every: 0.5, more_than: 3}\n", &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    cr_expect_eq(watch(&f, w, 2.0, &now), 0);
    double pos[3], R[9];
    ph_world_part_pose(w, 1, 0, pos, R);
    cr_log_info("tower standing: b's first block at %.1f mm", pos[1] * 1000);
    cr_expect_eq(f.count, 0, "a standing tower counted %d", f.count);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, -SH_PI / 2); /* as test_robots.c's */
    ph_world_set_command(w, 0, 1, PH_MODE_POSITION, SH_PI / 2);
    int64_t verdict_us = -1;
    int verdicts = watch_until(&f, w, 6.0, &now, &verdict_us);
    ph_world_part_pose(w, 1, 0, pos, R);
    cr_log_info("tower: b's first block at %.1f mm, counted %d, fell at %.2f s, tilt %.0f deg",
                pos[1] * 1000, f.count, f.fell_us * 1e-6, ph_world_up_tilt(w) * 180 / SH_PI);
    cr_assert(pos[1] < 0.1, "setup: the tower did not fall (%.3f m)", pos[1]);
    cr_expect_eq(verdicts, 1, "the verdict comes once, not %d times", verdicts);
    cr_expect(f.count > 3 && f.fell_us > 2000000, "count %d, fell at %lld us", f.count,
              (long long)f.fell_us);
    cr_expect(f.tilt_fell_us > 2000000, "the tilt test saw it too");
    cr_expect_eq(f.episodes, 0, "a tower on its side is not upside down");
    /* the summary gives the verdict's time in seconds */
    json_t *sum = json_object();
    cr_assert_eq(cs_falls_summary(&f, now, sum), 0);
    cr_expect_float_eq(json_real_value(json_object_get(sum, "authors_fell_at_s")), verdict_us * 1e-6, 1e-9,
                       "authors_fell_at_s %g against the verdict at %lld us",
                       json_real_value(json_object_get(sum, "authors_fell_at_s")), (long long)verdict_us);
    json_decref(sum);
    /* the log holds the test's first count and its verdict, at least more_than samples of 0.5 s apart */
    tc_event ev[16];
    int n = tc_bus_events(ev, 16), k = 0;
    const tc_event *authors[2] = {NULL, NULL};
    for (int i = 0; i < n; i++)
        if (ev[i].kind == GAITLEARN_EVENT_T_AUTHORS_FALL && k < 2)
            authors[k++] = &ev[i];
    cr_assert_eq(k, 2, "%d events of the authors' test", k);
    cr_expect_str_eq(authors[0]->detail, "the authors' fall test counts b: 1");
    cr_expect_eq(authors[1]->utime, verdict_us);
    cr_expect(authors[1]->utime - authors[0]->utime >= 3 * 500000, "first count at %lld us, verdict at %lld us",
              (long long)authors[0]->utime, (long long)authors[1]->utime);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* test_robots.c's rearing caterpillar: its head block turned past 60 deg is
 * no fall of any test: the caterpillar has no authors' test (the authors
 * gave it none), and it is neither tilted nor upside down. */
Test(falls, rearing_caterpillar_is_no_fall)
{
    rb_model *m = tp_load("robots/mtran-caterpillar.yaml");
    cr_assert_eq(m->falls.kind, RB_FALL_NONE);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch(&f, w, m->settle, &now);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, SH_PI / 2);
    watch(&f, w, 5.0, &now);
    cr_log_info("caterpillar rearing: tilt %.1f deg, max %.1f deg", ph_world_up_tilt(w) * 180 / SH_PI,
                f.max_tilt * 180 / SH_PI);
    cr_expect_eq(f.count, 0);
    cr_expect_eq(f.tilt_fell_us, -1, "tilt test fired at %lld us", (long long)f.tilt_fell_us);
    cr_expect_eq(f.episodes, 0);
    cr_expect(f.max_tilt < SH_PI / 6, "max tilt %.1f deg", f.max_tilt * 180 / SH_PI);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* The M-TRAN walkers resting in their poses under the Fig. 6 profile: the
 * authors' tests (mini walker: x1's bank angle past 0; walker: o1 below
 * 5 cm, its first block rests at 16.5 cm) count nothing. */
static void rests_uncounted(const char *file, rb_fall_kind kind)
{
    rb_model *m = tp_load(file);
    cr_assert_eq(m->falls.kind, kind);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran-asran"));
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch(&f, w, m->settle + 10, &now);
    cr_expect_eq(f.count, 0, "%s: counted %d", file, f.count);
    cr_expect_eq(f.episodes, 0);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(falls, resting_mini_walker_is_no_fall)
{
    rests_uncounted("robots/mtran-mini-walker.yaml", RB_FALL_BANK_ABOVE);
}

Test(falls, resting_walker_is_no_fall)
{
    rests_uncounted("robots/mtran-walker.yaml", RB_FALL_BELOW);
}

/* Turns every body of the world 180 deg about the world x axis through
 * the centre of mass, lifted so the robot lies on its back on the floor. */
static void turn_over(ph_world *w)
{
    double c[3];
    ph_world_com(w, c);
    dMatrix3 flip;
    dRFromAxisAndAngle(flip, 1, 0, 0, SH_PI);
    for (int i = 0; i < w->n_body; i++) {
        const dReal *p = dBodyGetPosition(w->body[i]), *R = dBodyGetRotation(w->body[i]);
        dMatrix3 Rn;
        dMultiply0_333(Rn, flip, R);
        dBodySetRotation(w->body[i], Rn);
        dBodySetPosition(w->body[i], p[0], 2 * c[1] - p[1] + 0.02, 2 * c[2] - p[2]);
        dBodySetLinearVel(w->body[i], 0, 0, 0);
        dBodySetAngularVel(w->body[i], 0, 0, 0);
    }
}

Test(falls, crawler_turned_over_is_upside_down)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml");
    ph_world *w = tp_world(m, ph_profile_find("ussr"));
    cs_falls f;
    cs_falls_init(&f, m);
    int64_t now = 0;
    watch(&f, w, 5.0, &now);
    cr_expect_eq(f.episodes, 0, "a standing crawler is upside down");
    turn_over(w);
    watch(&f, w, 5.0, &now);
    cr_log_info("crawler turned over: tilt %.1f deg, %d episode(s)", ph_world_up_tilt(w) * 180 / SH_PI,
                f.episodes);
    cr_expect(ph_world_up_tilt(w) > 150 * SH_PI / 180);
    cr_expect_eq(f.episodes, 1);
    cr_expect(f.upside && now - f.upside_from_us > 4900000, "upside down for %lld us",
              (long long)(now - f.upside_from_us));
    ph_world_destroy(w);
    rb_model_free(m);
}
