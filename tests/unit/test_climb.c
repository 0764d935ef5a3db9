/* Hill climbing and SPSA on scripted rewards: a reward that prefers a known
 * parameter vector is climbed toward it, from the reward alone. */
#include <criterion/criterion.h>
#include <math.h>

#include "gl_climb.h"

static const gl_real target[6] = {0.8, 0.2, 0.9, 0.35, 0.6, 0.05};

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
    gl_climb_config c = {.method = m, .n = 6, .wrap_mask = (1u << 2) | (1u << 5),
                         .sigma = 0.05, .forget = 0.1, .gain = 0.1};
    return c;
}

/* Climbs for `n` rewards of -distance^2 (+ noise); returns the final distance
 * of the vector it would keep (hill: best; spsa: the estimate). */
static double climb(gl_climb_method m, int n, double noise, uint32_t seed)
{
    gl_climb_config cfg = config(m);
    if (noise == 0)
        cfg.forget = 0; /* nothing to forget: the classic climber */
    gl_real x0[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    gl_climb c;
    gl_climb_init(&c, &cfg, x0, seed, 3);
    gl_rng rng;
    gl_rng_seed(&rng, seed, 99);
    for (int i = 0; i < n; i++) {
        double d = distance(gl_climb_params(&c));
        gl_climb_reward(&c, &cfg, -d * d + noise * (2 * gl_rng_unit(&rng) - 1));
        for (int k = 0; k < 6; k++)
            cr_assert(c.x[k] >= 0 && c.x[k] <= 1, "parameter %d = %g left [0, 1]", k, c.x[k]);
    }
    return distance(c.best);
}

Test(climb, hill_climbing_reaches_the_preferred_vector)
{
    double start = distance((gl_real[6]){0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
    for (uint32_t seed = 1; seed <= 5; seed++) {
        double d = climb(GL_CLIMB_HILL, 600, 0, seed);
        cr_assert_lt(d, 0.08, "seed %u: distance %g (start %g)", seed, d, start);
    }
}

Test(climb, spsa_reaches_the_preferred_vector)
{
    for (uint32_t seed = 1; seed <= 5; seed++) {
        double d = climb(GL_CLIMB_SPSA, 600, 0, seed);
        cr_assert_lt(d, 0.08, "seed %u: distance %g", seed, d);
    }
}

Test(climb, both_climb_through_reward_noise)
{
    /* Noise of +-0.01 against a start reward of -0.36. */
    for (uint32_t seed = 1; seed <= 3; seed++) {
        cr_assert_lt(climb(GL_CLIMB_HILL, 800, 0.01, seed), 0.15, "hill, seed %u", seed);
        cr_assert_lt(climb(GL_CLIMB_SPSA, 800, 0.01, seed), 0.15, "spsa, seed %u", seed);
    }
}

Test(climb, hill_keeps_better_and_reverts_worse)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_real x0[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    gl_climb c;
    gl_climb_init(&c, &cfg, x0, 1, 0);
    cr_assert_eq(c.x[0], 0.5, "iteration 0 plays the start vector");
    gl_climb_reward(&c, &cfg, 1.0);
    cr_assert_eq(c.record, 1.0);
    gl_real tried[6];
    for (int i = 0; i < 6; i++) {
        tried[i] = c.x[i];
        cr_assert_leq(fabs(c.x[i] - 0.5), cfg.sigma + 1e-12, "perturbation within sigma");
    }
    gl_climb_reward(&c, &cfg, 0.0); /* worse: revert, record fades by forget */
    cr_assert_eq(c.kept, 0);
    cr_assert_eq(c.best[0], 0.5);
    cr_assert_float_eq(c.record, 0.9, 1e-12);
    for (int i = 0; i < 6; i++)
        tried[i] = c.x[i];
    gl_climb_reward(&c, &cfg, 2.0); /* better: keep */
    cr_assert_eq(c.kept, 1);
    for (int i = 0; i < 6; i++)
        cr_assert_eq(c.best[i], tried[i]);
}

Test(climb, spsa_steps_along_the_measured_difference)
{
    gl_climb_config cfg = config(GL_CLIMB_SPSA);
    gl_real x0[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    gl_climb c;
    gl_climb_init(&c, &cfg, x0, 2, 0);
    for (int i = 0; i < 6; i++)
        cr_assert_float_eq(c.x[i], 0.5 + c.delta[i] * cfg.sigma, 1e-12, "+ half first");
    int8_t delta[6];
    for (int i = 0; i < 6; i++)
        delta[i] = c.delta[i];
    gl_climb_reward(&c, &cfg, 0.011);
    for (int i = 0; i < 6; i++)
        cr_assert_float_eq(c.x[i], 0.5 - delta[i] * cfg.sigma, 1e-12, "then the - half");
    gl_climb_reward(&c, &cfg, 0.010); /* R+ > R-: step gain (R+ - R-) / (2 sigma) toward +delta */
    cr_assert_eq(c.kept, 1);
    for (int i = 0; i < 6; i++)
        cr_assert_float_eq(c.best[i], 0.5 + delta[i] * 0.001, 1e-9);
    gl_climb_reward(&c, &cfg, 1.0);
    gl_climb_reward(&c, &cfg, 0.0); /* a huge difference: the step is clipped to sigma */
    for (int i = 0; i < 6; i++)
        cr_assert_leq(fabs(c.best[i] - (0.5 + delta[i] * 0.001)), cfg.sigma + 1e-12);
}

Test(climb, same_seed_same_choices_other_module_other_choices)
{
    gl_climb_config cfg = config(GL_CLIMB_HILL);
    gl_real x0[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
    gl_climb a, b, other;
    gl_climb_init(&a, &cfg, x0, 7, 1);
    gl_climb_init(&b, &cfg, x0, 7, 1);
    gl_climb_init(&other, &cfg, x0, 7, 2);
    for (int i = 0; i < 50; i++) {
        gl_climb_reward(&a, &cfg, i % 3);
        gl_climb_reward(&b, &cfg, i % 3);
        gl_climb_reward(&other, &cfg, i % 3);
    }
    cr_assert_arr_eq(a.x, b.x, sizeof a.x);
    cr_assert_neq(memcmp(a.x, other.x, sizeof a.x), 0);
}

Test(climb, bad_settings_are_named)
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
}
