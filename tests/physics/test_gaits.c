/* Scripted gaits on the real world: the millipede's best-known controller
 * beats random actions, the snake moves under a travelling-wave gait table,
 * runs are bit-identical for the same robot, gait and seed, and the contact
 * counts a run reports are those its broad phase found. */
#include <criterion/criterion.h>
#include <string.h>

#include "app/ap_run.h"
#include "tp_util.h"

/* One physics-only run; profile NULL: the robot's default. */
static ap_run_result run_gait(const char *robot, const char *gait,
                              const char *profile, double seconds, uint64_t seed)
{
    rb_model *m = tp_load(robot);
    sh_err err;
    gt_gait *g = gt_gait_load(gait, m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    const ph_profile *p = profile ? ph_profile_find(profile)
                                  : ph_profile_default(m->mod[0].type);
    cr_assert_not_null(p, "no profile %s", profile);
    ap_run_opts o = {seconds, seed, NULL};
    ap_run_result r;
    cr_assert_eq(ap_run_physics(m, p, g, &o, &r, &err), 0, "%s", err.msg);
    cr_expect_eq(r.health & (PH_HEALTH_NAN | PH_HEALTH_EXPLODED), 0);
    gt_gait_free(g);
    rb_model_free(m);
    return r;
}

static double run_speed(const char *robot, const char *gait, double seconds,
                        uint64_t seed)
{
    return run_gait(robot, gait, NULL, seconds, seed).speed;
}

Test(gaits, millipede_best_beats_random)
{
    const char *robot = "robots/atron-millipede-L08.yaml";
    double best = run_speed(robot, "robots/gaits/millipede-best.yaml", 63, 0);
    double rnd = 0;
    for (uint64_t s = 1; s <= 3; s++)
        rnd += run_speed(robot, "robots/gaits/random-actions.yaml", 63, s) / 3;
    cr_log_info("millipede-L08, 63 s: best-known %.2f cm/s, random (3 seeds) "
                "%.2f cm/s", best * 100, rnd * 100);
    cr_expect(best > 0.02, "best-known only %.2f cm/s", best * 100);
    cr_expect(best > 3 * rnd, "best %.2f cm/s not clearly above random %.2f",
              best * 100, rnd * 100);
}

Test(gaits, snake_moves_with_travelling_wave)
{
    double v = run_speed("robots/atron-snake7.yaml", "robots/gaits/snake-wave.yaml",
                         70, 0);
    double hold = run_speed("robots/atron-snake7.yaml", "robots/gaits/hold.yaml",
                            70, 0);
    cr_log_info("snake7, 70 s: wave %.2f cm/s, holding %.3f cm/s", v * 100,
                hold * 100);
    cr_expect(v > 0.005, "snake only %.2f cm/s", v * 100);
    /* 5x, not more: over 8 orders of the same contacts (sim_host/README.md,
     * "The sphere broad phase") the wave's velocity spans 0.58-1.27 cm/s and
     * 6.5-15.8x the holding drift. */
    cr_expect(v > 5 * hold, "wave %.2f cm/s, only %.1fx the holding drift", v * 100, v / hold);
}

/* Records every body position at every step. */
static void trajectory(uint64_t seed, double *out, int steps)
{
    rb_model *m = tp_load("robots/atron-millipede-L04.yaml");
    sh_err err;
    gt_gait *g = gt_gait_load("robots/gaits/random-actions.yaml", m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr"));
    gt_run run;
    gt_run_init(&run, g, seed);
    for (int i = 0; i < steps; i++) {
        gt_apply(g, &run, w, i * 0.01);
        ph_world_step(w, 1);
        ph_world_com(w, &out[3 * i]);
    }
    double R[9];
    for (int i = 0; i < m->n_mod; i++)
        ph_world_module_pose(w, i, &out[3 * steps + 3 * i], R);
    ph_world_destroy(w);
    gt_gait_free(g);
    rb_model_free(m);
}

Test(gaits, same_seed_is_bit_identical)
{
    enum { STEPS = 2100, N = 3 * STEPS + 3 * 16 };
    static double a[N], b[N], c[N];
    memset(a, 0, sizeof a);
    memset(b, 0, sizeof b);
    memset(c, 0, sizeof c);
    trajectory(7, a, STEPS);
    trajectory(7, b, STEPS);
    trajectory(8, c, STEPS);
    cr_expect(memcmp(a, b, sizeof a) == 0, "same seed, different trajectory");
    cr_expect(memcmp(a, c, sizeof a) != 0, "seed has no effect");
}

/* Two worlds stepped alternately in one process give the same trajectory
 * as one world alone (each world keeps its own copy of ODE's solver RNG). */
Test(gaits, interleaved_worlds_stay_deterministic)
{
    enum { STEPS = 700 };
    static double solo[3 * STEPS], mixed[3 * STEPS];
    rb_model *m = tp_load("robots/atron-millipede-L04.yaml");
    sh_err err;
    gt_gait *g = gt_gait_load("robots/gaits/random-actions.yaml", m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    for (int pass = 0; pass < 2; pass++) {
        ph_world *a = tp_world(m, ph_profile_find("ussr"));
        ph_world *b = pass ? tp_world(m, ph_profile_find("ussr")) : NULL;
        gt_run ra, rb;
        gt_run_init(&ra, g, 3);
        gt_run_init(&rb, g, 4);
        for (int i = 0; i < STEPS; i++) {
            gt_apply(g, &ra, a, i * 0.01);
            ph_world_step(a, 1);
            ph_world_com(a, &(pass ? mixed : solo)[3 * i]);
            if (b) {
                gt_apply(g, &rb, b, i * 0.01);
                ph_world_step(b, 1);
            }
        }
        ph_world_destroy(a);
        ph_world_destroy(b);
    }
    cr_expect(memcmp(solo, mixed, sizeof solo) == 0,
              "a second world changed the first one's trajectory");
    gt_gait_free(g);
    rb_model_free(m);
}

Test(gaits, contact_counts_follow_the_contacts)
{
    const char *robot = "robots/atron-millipede-L08.yaml";
    const char *hold = "robots/gaits/hold.yaml";
    ap_run_result s = run_gait(robot, hold, "ussr-asran", 2, 0);
    ap_run_result h = run_gait(robot, hold, "ussr-asran-hash", 2, 0);
    ap_run_result w = run_gait(robot, "robots/gaits/millipede-best.yaml", "ussr-asran", 2, 0);
    cr_log_info("millipede-L08 at rest: %.2f pairs, %.2f contacts per step; "
                "walking: %.2f, %.2f", s.pairs_per_step, s.contacts_per_step,
                w.pairs_per_step, w.contacts_per_step);
    /* Both broad phases hand the near callback the same pairs. */
    cr_expect_eq(s.pairs_per_step, h.pairs_per_step);
    cr_expect_eq(s.contacts_per_step, h.contacts_per_step);
    /* Its 8 feet stand (7.7 pairs a step: one rocks), at most 8 contacts
     * a pair. */
    cr_expect_geq(s.pairs_per_step, 6);
    cr_expect_geq(s.contacts_per_step, s.pairs_per_step);
    cr_expect_leq(s.contacts_per_step, 8 * s.pairs_per_step);
    /* A walking leg is lifted part of the time: fewer contacts than at rest. */
    cr_expect_lt(w.contacts_per_step, s.contacts_per_step);
}
