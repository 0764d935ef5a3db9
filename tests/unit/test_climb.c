/* Hill climbing and SPSA on scripted noisy rewards: a reward that prefers a
 * known parameter vector is climbed toward it from the reward alone, with
 * greedy evaluations of the incumbent every EVAL iterations, as the CPG
 * FMUs schedule them. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "gl_climb.h"

#define EVAL 5

static const gl_real target[6] = {0.8, 0.2, 0.9, 0.35, 0.6, 0.05};
static const gl_real start[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};

/* Parameters 2 and 5 are circular (phases): distance wraps. */
static double distance(const gl_real *x)
{
    double s = 0;
    for (int i = 0; i < 6; i++) {
        double d = x[i] - target[i];
        if (i == 2 || i == 5)
            d = remainder(d, 1.0);
        s += d * d;
    }
    return sqrt(s);
}

static gl_climb_config config(gl_climb_method m)
{
    return (gl_climb_config){.method = m, .n = 6, .wrap_mask = (1u << 2) | (1u << 5), .sigma = 0.05,
                             .adapt = 0.2, .step = 0.05, .stability = 20, .calibrate = 3};
}

/* The reward of a vector: 1 - distance^2 (1 at the optimum, 0.43 at the
 * start, distance 0.758), plus uniform noise of +-noise. */
static double reward(const gl_real *x, double noise, gl_rng *rng)
{
    double d = distance(x);
    return 1 - d * d + noise * (2 * gl_rng_unit(rng) - 1);
}

/* Climbs for n iterations; returns the final distance of the incumbent.
 * Checks on the way that a worse measured candidate never replaces it. */
static double climb(gl_climb_config cfg, int n, double noise, uint32_t seed)
{
    gl_climb c;
    gl_climb_init(&c, &cfg, start, seed, 3);
    gl_rng rng;
    gl_rng_seed(&rng, seed, 99);
    for (int k = 0; k < n; k++) {
        if (k > 0)
            gl_climb_next(&c, &cfg, k % EVAL == 0);
        gl_real before[6], record = c.record;
        memcpy(before, c.best, sizeof before);
        uint8_t play = c.play;
        double r = reward(gl_climb_params(&c), noise, &rng);
        gl_climb_reward(&c, &cfg, r);
        bool moved = memcmp(before, c.best, sizeof before) != 0;
        if (cfg.method == GL_CLIMB_HILL && moved) {
            cr_assert_eq(play, GL_PLAY_CANDIDATE, "only a judged candidate replaces the incumbent");
            cr_assert_gt(r, record, "iteration %d: a candidate measured %g replaced an incumbent of %g", k, r, record);
            cr_assert_eq(c.record, r);
        }
        if (cfg.method == GL_CLIMB_HILL && play == GL_PLAY_CANDIDATE && !moved)
            cr_assert_eq(c.record, record, "a rejected reward never moves the record");
        for (int i = 0; i < 6; i++)
            cr_assert(c.x[i] >= 0 && c.x[i] <= 1, "parameter %d = %g left [0, 1]", i, c.x[i]);
    }
    return distance(c.best);
}

/* Start distance 0.758 (reward 0.43), 600 iterations, 5 seeds.  Noise
 * +-0.02 (sd 0.012) is 3.5 % of the reward range between start and optimum;
 * near the optimum it hides differences below d^2 ~ 0.02, so a hill climber
 * that judges one sample per candidate ends within the noise floor (d 0.2:
 * reward within 0.04, twice the noise, of the optimum); SPSA averages over
 * many estimates and gets closer. */
Test(climb, hill_climbs_to_the_optimum_through_noise)
{
    for (uint32_t seed = 1; seed <= 5; seed++) {
        cr_assert_lt(climb(config(GL_CLIMB_HILL), 600, 0, seed), 0.05, "seed %u, no noise", seed);
        cr_assert_lt(climb(config(GL_CLIMB_HILL), 600, 0.02, seed), 0.2, "seed %u, noise 0.02", seed);
    }
}

Test(climb, spsa_climbs_to_the_optimum_through_noise)
{
    for (uint32_t seed = 1; seed <= 5; seed++) {
        cr_assert_lt(climb(config(GL_CLIMB_SPSA), 600, 0, seed), 0.05, "seed %u, no noise", seed);
        cr_assert_lt(climb(config(GL_CLIMB_SPSA), 600, 0.02, seed), 0.1, "seed %u, noise 0.02", seed);
    }
}

Test(climb, a_random_walk_of_the_same_steps_ends_far_away)
{
    /* Baseline for the tolerance above: a random walk of the same steps
     * (every candidate kept) ends far from the optimum. */
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    double far = 0;
    for (uint32_t seed = 1; seed <= 5; seed++) {
        gl_climb c;
        gl_climb_init(&c, &cfg, start, seed, 3);
        gl_climb_reward(&c, &cfg, 0);
        for (int k = 1; k < 600; k++) {
            gl_climb_next(&c, &cfg, false);
            gl_climb_reward(&c, &cfg, c.record + 1); /* always "better" */
        }
        far += distance(c.best) / 5;
    }
    cr_assert_gt(far, 0.2, "a random walk ends %g from the optimum on average", far);
}

Test(climb, hill_evaluates_keeps_better_and_drops_worse)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_climb c;
    gl_climb_init(&c, &cfg, start, 1, 0);
    cr_assert_eq(c.play, GL_PLAY_INCUMBENT, "iteration 0 measures the start vector");
    cr_assert_eq(c.x[0], 0.5);
    gl_climb_reward(&c, &cfg, 1.0);
    cr_assert_eq(c.record, 1.0);
    gl_climb_next(&c, &cfg, false);
    cr_assert_eq(c.play, GL_PLAY_CANDIDATE);
    for (int i = 0; i < 6; i++)
        cr_assert_leq(fabs(c.x[i] - 0.5), cfg.sigma + 1e-12, "perturbation within the step");
    gl_climb_reward(&c, &cfg, 0.0); /* worse: dropped, the record stays */
    cr_assert_eq(c.kept, 0);
    cr_assert_arr_eq(c.best, start, sizeof start);
    cr_assert_eq(c.record, 1.0);
    gl_climb_next(&c, &cfg, true); /* an evaluation plays the incumbent again */
    cr_assert_arr_eq(c.x, start, sizeof start);
    gl_climb_reward(&c, &cfg, 0.8); /* and re-measures it: the mean of 1.0 and 0.8 */
    cr_assert_float_eq(c.record, 0.9, 1e-12);
    gl_climb_next(&c, &cfg, false);
    gl_real tried[6];
    memcpy(tried, c.x, sizeof tried);
    gl_climb_reward(&c, &cfg, 2.0); /* better: kept, one measurement */
    cr_assert_eq(c.kept, 1);
    cr_assert_arr_eq(c.best, tried, sizeof tried);
    cr_assert_eq(c.record, 2.0);
    cr_assert_eq(c.n_meas, 1);
    gl_climb_next(&c, &cfg, true);
    gl_climb_reward(&c, &cfg, 1.0); /* a lucky 2.0 is measured down */
    cr_assert_float_eq(c.record, 1.5, 1e-12);
}

Test(climb, a_candidate_without_reward_is_played_again)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_climb c;
    gl_climb_init(&c, &cfg, start, 4, 0);
    gl_climb_next(&c, &cfg, false);
    cr_assert_eq(c.play, GL_PLAY_INCUMBENT, "not measured yet: evaluate first");
    gl_climb_reward(&c, &cfg, 0.5);
    gl_climb_next(&c, &cfg, false);
    gl_real cand[6];
    memcpy(cand, c.x, sizeof cand);
    gl_climb_next(&c, &cfg, true); /* its reward was lost; an evaluation comes */
    cr_assert_arr_eq(c.x, start, sizeof start);
    gl_climb_reward(&c, &cfg, 0.5);
    gl_climb_next(&c, &cfg, false);
    cr_assert_arr_eq(c.x, cand, sizeof cand, "the pending candidate is judged, not replaced");
}

Test(climb, the_step_follows_the_one_fifth_rule)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_climb c;
    gl_climb_init(&c, &cfg, start, 5, 0);
    gl_climb_reward(&c, &cfg, 0);
    for (int k = 0; k < 5; k++) { /* one success in five: the step is back where it was */
        gl_climb_next(&c, &cfg, false);
        gl_climb_reward(&c, &cfg, k == 0 ? c.record + 1 : c.record - 1);
    }
    cr_assert_float_eq(c.s, cfg.sigma, 1e-12);
    cr_assert_eq(c.accepted, 1);
    cr_assert_eq(c.judged, 5);
    for (int k = 0; k < 100; k++) { /* failures only: down to sigma / 8 and no further */
        gl_climb_next(&c, &cfg, false);
        gl_climb_reward(&c, &cfg, c.record - 1);
    }
    cr_assert_float_eq(c.s, cfg.sigma / 8, 1e-12);
    for (int k = 0; k < 100; k++) { /* successes only: up to 4 sigma */
        gl_climb_next(&c, &cfg, false);
        gl_climb_reward(&c, &cfg, c.record + 1);
    }
    cr_assert_float_eq(c.s, 4 * cfg.sigma, 1e-12);
}

Test(climb, spsa_gains_follow_spall)
{
    gl_climb_config cfg = config(GL_CLIMB_SPSA);
    gl_climb c;
    gl_climb_init(&c, &cfg, start, 2, 0);
    gl_climb_reward(&c, &cfg, 0.5); /* iteration 0: theta_0 measured */
    double g_sum = 0;
    for (uint32_t k = 0; k < cfg.calibrate; k++) {
        double ck = cfg.sigma / pow(k + 1, 0.101);
        cr_assert_float_eq(gl_spsa_c(&cfg, k), ck, 1e-12);
        gl_climb_next(&c, &cfg, false);
        cr_assert_eq(c.play, GL_PLAY_PLUS);
        for (int i = 0; i < 6; i++)
            cr_assert_float_eq(c.x[i], 0.5 + c.delta[i] * ck, 1e-12, "+ half first");
        gl_climb_reward(&c, &cfg, 0.5 + 0.01 * (k + 1));
        gl_climb_next(&c, &cfg, false);
        cr_assert_eq(c.play, GL_PLAY_MINUS);
        for (int i = 0; i < 6; i++)
            cr_assert_float_eq(c.x[i], 0.5 - c.delta[i] * ck, 1e-12, "then the - half");
        gl_climb_reward(&c, &cfg, 0.5);
        g_sum += 0.01 * (k + 1) / (2 * ck);
        cr_assert_arr_eq(c.best, start, sizeof start, "no step while the gain is calibrated");
    }
    double a = cfg.step * pow(cfg.stability + 1, 0.602) / (g_sum / cfg.calibrate);
    cr_assert_float_eq(c.a, a, 1e-9 * a, "a = step (A + 1)^0.602 / mean |g|");
    for (uint32_t j = 0; j < 50; j += 7)
        cr_assert_float_eq(gl_spsa_a(&c, &cfg, j), a / pow(j + 1 + cfg.stability, 0.602), 1e-9 * a);
    /* the first step: a_0 g delta, toward the better half */
    gl_climb_next(&c, &cfg, false);
    int8_t delta[6];
    memcpy(delta, c.delta, sizeof delta);
    double ck = gl_spsa_c(&cfg, cfg.calibrate);
    gl_climb_reward(&c, &cfg, 0.51);
    gl_climb_next(&c, &cfg, true); /* an evaluation between the halves keeps the pair */
    cr_assert_arr_eq(c.x, c.best, sizeof c.x);
    gl_climb_reward(&c, &cfg, 0.5);
    gl_climb_next(&c, &cfg, false);
    cr_assert_eq(c.play, GL_PLAY_MINUS);
    gl_climb_reward(&c, &cfg, 0.5);
    double step = a / pow(1 + cfg.stability, 0.602) * 0.01 / (2 * ck);
    for (int i = 0; i < 6; i++)
        cr_assert_float_eq(c.best[i], 0.5 + delta[i] * step, 1e-9);
    /* a wild estimate: the step is clipped to 2 step */
    gl_climb_next(&c, &cfg, false);
    gl_real before[6];
    memcpy(before, c.best, sizeof before);
    gl_climb_reward(&c, &cfg, 100);
    gl_climb_next(&c, &cfg, false);
    gl_climb_reward(&c, &cfg, -100);
    for (int i = 0; i < 6; i++)
        cr_assert_leq(fabs(c.best[i] - before[i]), 2 * cfg.step + 1e-12);
}

Test(climb, pow_without_libm)
{
    const double xs[] = {1, 1.5, 2, 3.7, 21, 1000.5, 123456};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
        for (double p = -1; p <= 1.01; p += 0.101)
            cr_assert_float_eq(gl_pow(xs[i], p), pow(xs[i], p), 1e-12 * pow(xs[i], p), "%g^%g", xs[i], p);
}

Test(climb, same_seed_same_choices_other_module_other_choices)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_climb a, b, other;
    gl_climb_init(&a, &cfg, start, 7, 1);
    gl_climb_init(&b, &cfg, start, 7, 1);
    gl_climb_init(&other, &cfg, start, 7, 2);
    for (int i = 0; i < 50; i++) {
        gl_climb_next(&a, &cfg, i % EVAL == 0);
        gl_climb_next(&b, &cfg, i % EVAL == 0);
        gl_climb_next(&other, &cfg, i % EVAL == 0);
        gl_climb_reward(&a, &cfg, i % 3);
        gl_climb_reward(&b, &cfg, i % 3);
        gl_climb_reward(&other, &cfg, i % 3);
    }
    cr_assert_arr_eq(a.x, b.x, sizeof a.x);
    cr_assert_neq(memcmp(a.best, other.best, sizeof a.best), 0);
}

Test(climb, bad_settings_and_states_are_named)
{
    gl_climb_config cfg = config(GL_CLIMB_SPSA);
    const char *f;
    cr_assert_eq(gl_climb_config_check(&cfg, &f), 0);
    cfg.sigma = 0.7;
    cr_assert_eq(gl_climb_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "sigma");
    cfg = config(GL_CLIMB_SPSA);
    cfg.n = 13;
    cr_assert_eq(gl_climb_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "parameters");
    cfg = config(GL_CLIMB_SPSA);
    cfg.calibrate = 0;
    cr_assert_eq(gl_climb_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "calibrate");
    cfg = config(GL_CLIMB_HILL);
    gl_climb c;
    gl_climb_init(&c, &cfg, start, 1, 0);
    cr_assert_eq(gl_climb_state_check(&c, &cfg, &f), 0);
    c.s = 1;
    cr_assert_eq(gl_climb_state_check(&c, &cfg, &f), -1);
    cr_assert_str_eq(f, "climb: step outside its bounds");
    gl_climb_init(&c, &cfg, start, 1, 0);
    c.record = NAN;
    cr_assert_eq(gl_climb_state_check(&c, &cfg, &f), -1);
    cr_assert_str_eq(f, "climb: a reward is not finite");
}
