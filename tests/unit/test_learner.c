/* Algorithm 1 on scripted rewards: one rule per test. */
#include <criterion/criterion.h>
#include <math.h>

#include "gl_learner.h"

static gl_learner_config paper(gl_real epsilon)
{
    return (gl_learner_config){GL_STRATEGY_PAPER, 0.1, epsilon, 3};
}

/* Plays the initialisation phase, rewarding action a with rewards[a]. */
static void initialise(gl_learner *l, const gl_learner_config *c, const gl_real *rewards)
{
    for (int i = 0; i < c->n_actions; i++)
        gl_learner_reward(l, c, rewards[gl_learner_action(l)]);
}

Test(learner, initialisation_plays_every_action_once_in_random_order)
{
    gl_learner_config c = {GL_STRATEGY_PAPER, 0.1, 0.2, 5};
    int first_seen[5] = {0};
    for (uint32_t seed = 0; seed < 200; seed++) {
        gl_learner l;
        gl_learner_init(&l, &c, seed, 7);
        int played = 0;
        for (int i = 0; i < 5; i++) {
            uint8_t a = gl_learner_action(&l);
            cr_assert(gl_learner_initialising(&l, &c));
            cr_assert_eq(played & (1 << a), 0, "action %d played twice during initialisation", a);
            played |= 1 << a;
            if (i == 0)
                first_seen[a]++;
            gl_learner_reward(&l, &c, (gl_real)(10 + a));
        }
        cr_assert_eq(played, 0x1f);
        cr_assert_not(gl_learner_initialising(&l, &c));
        for (int a = 0; a < 5; a++)
            cr_assert_eq(l.q[a], (gl_real)(10 + a), "Q[%d] must equal its first reward", a);
    }
    for (int a = 0; a < 5; a++)
        cr_assert_gt(first_seen[a], 20, "action %d starts only %d of 200 orders", a, first_seen[a]);
}

Test(learner, ema_update_after_initialisation)
{
    gl_learner_config c = paper(0);
    gl_learner l;
    gl_learner_init(&l, &c, 1, 0);
    initialise(&l, &c, (gl_real[]){1.0, 2.0, 3.0});
    uint8_t a = gl_learner_action(&l);
    cr_assert_eq(a, 2, "greedy must pick the best action");
    gl_learner_reward(&l, &c, 1.0); /* below max Q: no repeat */
    cr_assert_float_eq(l.q[2], 3.0 + 0.1 * (1.0 - 3.0), 1e-12);
}

Test(learner, repeats_when_reward_beats_max_q)
{
    gl_learner_config c = paper(1.0); /* always random choice unless repeating */
    for (uint32_t seed = 0; seed < 50; seed++) {
        gl_learner l;
        gl_learner_init(&l, &c, seed, 0);
        initialise(&l, &c, (gl_real[]){1.0, 2.0, 3.0});
        for (int k = 0; k < 20; k++) {
            uint8_t a = gl_learner_action(&l);
            gl_learner_reward(&l, &c, 100.0 + k * 100.0); /* always above every estimate */
            cr_assert(l.repeated);
            cr_assert_eq(gl_learner_action(&l), a, "seed %u: must repeat action %d", seed, a);
        }
    }
}

Test(learner, no_repeat_when_reward_does_not_beat_max_q)
{
    gl_learner_config c = paper(0);
    gl_learner l;
    gl_learner_init(&l, &c, 3, 0);
    initialise(&l, &c, (gl_real[]){5.0, 1.0, 1.0});
    cr_assert_eq(gl_learner_action(&l), 0);
    /* R = 4 < max Q after the update (Q[0] = 4.9): greedy again, action 0. */
    gl_learner_reward(&l, &c, 4.0);
    cr_assert_not(l.repeated);
    cr_assert_eq(gl_learner_action(&l), 0);
}

Test(learner, greedy_ties_are_broken_at_random)
{
    gl_learner_config c = paper(0);
    int picked[3] = {0};
    for (uint32_t seed = 0; seed < 400; seed++) {
        gl_learner l;
        gl_learner_init(&l, &c, seed, 0);
        initialise(&l, &c, (gl_real[]){2.0, 2.0, 1.0});
        picked[gl_learner_action(&l)]++;
    }
    cr_assert_eq(picked[2], 0, "a lower estimate is never greedy");
    cr_assert_gt(picked[0], 120);
    cr_assert_gt(picked[1], 120);
}

Test(learner, epsilon_sets_the_exploration_rate)
{
    gl_learner_config c = paper(0.2);
    gl_learner l;
    gl_learner_init(&l, &c, 11, 0);
    initialise(&l, &c, (gl_real[]){3.0, 1.0, 1.0});
    int off_greedy = 0, n = 20000;
    for (int k = 0; k < n; k++) {
        gl_learner_reward(&l, &c, l.q[gl_learner_action(&l)]); /* R = Q: estimates fixed */
        off_greedy += gl_learner_action(&l) != 0;
    }
    /* Random choice lands off the greedy action 2/3 of the time: 0.2 * 2/3. */
    double rate = (double)off_greedy / n;
    cr_assert(fabs(rate - 0.2 * 2.0 / 3.0) < 0.01, "off-greedy rate %.4f, expected 0.1333", rate);
}

Test(learner, ase_rule_repeats_when_reward_beats_own_estimate)
{
    gl_learner_config c = {GL_STRATEGY_ASE, 0.1, 0, 3};
    gl_learner l;
    gl_learner_init(&l, &c, 5, 0);
    initialise(&l, &c, (gl_real[]){1.0, 2.0, 9.0});
    cr_assert_eq(gl_learner_action(&l), 2);
    gl_learner_reward(&l, &c, 9.0); /* not above Q[2]: no repeat; greedy 2 */
    cr_assert_not(l.repeated);
    /* Force the current action to 0 and reward it above Q[0] but below max Q. */
    l.action = 0;
    gl_learner_reward(&l, &c, 5.0);
    cr_assert(l.repeated, "ASE repeats when R > Q[current]");
    cr_assert_eq(gl_learner_action(&l), 0);

    gl_learner_config p = paper(0);
    gl_learner m;
    gl_learner_init(&m, &p, 5, 0);
    initialise(&m, &p, (gl_real[]){1.0, 2.0, 9.0});
    m.action = 0;
    gl_learner_reward(&m, &p, 5.0);
    cr_assert_not(m.repeated, "the paper's rule does not repeat below max Q");
}

Test(learner, random_policy_is_uniform_and_never_repeats)
{
    gl_learner_config c = {GL_STRATEGY_RANDOM, 0.1, 0, 3};
    gl_learner l;
    gl_learner_init(&l, &c, 9, 0);
    int count[3] = {0};
    for (int k = 0; k < 30000; k++) {
        gl_learner_reward(&l, &c, 1000.0 + k);
        cr_assert_not(l.repeated);
        count[gl_learner_action(&l)]++;
    }
    for (int a = 0; a < 3; a++)
        cr_assert(fabs(count[a] / 30000.0 - 1.0 / 3) < 0.015, "action %d: %d of 30000", a, count[a]);
}

Test(learner, same_seed_same_decisions_other_seed_other_decisions)
{
    gl_learner_config c = paper(0.5);
    gl_learner a, b, d;
    gl_learner_init(&a, &c, 42, 3);
    gl_learner_init(&b, &c, 42, 3);
    gl_learner_init(&d, &c, 43, 3);
    int differ = 0;
    for (int k = 0; k < 500; k++) {
        gl_real r = (gl_real)((k * 7919) % 13);
        gl_learner_reward(&a, &c, r);
        gl_learner_reward(&b, &c, r);
        gl_learner_reward(&d, &c, r);
        cr_assert_eq(gl_learner_action(&a), gl_learner_action(&b));
        differ += gl_learner_action(&a) != gl_learner_action(&d);
    }
    cr_assert_gt(differ, 50, "a different seed should change the decisions");
}

Test(learner, config_check_names_the_bad_field)
{
    const char *field = NULL;
    gl_learner_config c = paper(0.2);
    cr_assert_eq(gl_learner_config_check(&c, &field), 0);
    struct { gl_learner_config c; const char *field; } bad[] = {
        {{GL_STRATEGY_PAPER, 0, 0.2, 3}, "alpha"},
        {{GL_STRATEGY_PAPER, 1.5, 0.2, 3}, "alpha"},
        {{GL_STRATEGY_PAPER, NAN, 0.2, 3}, "alpha"},
        {{GL_STRATEGY_PAPER, 0.1, -0.1, 3}, "epsilon"},
        {{GL_STRATEGY_PAPER, 0.1, 1.01, 3}, "epsilon"},
        {{GL_STRATEGY_PAPER, 0.1, 0.2, 0}, "n_actions"},
        {{GL_STRATEGY_PAPER, 0.1, 0.2, GL_MAX_ACTIONS + 1}, "n_actions"},
        {{(gl_strategy)7, 0.1, 0.2, 3}, "strategy"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cr_assert_eq(gl_learner_config_check(&bad[i].c, &field), -1, "case %zu", i);
        cr_assert_str_eq(field, bad[i].field);
    }
}

/* gl_rng.h's generator is xoshiro128** 1.1: from the state {1, 2, 3, 4}
 * its authors' C code (prng.di.unimi.it/xoshiro128starstar.c) gives these
 * ten numbers (the values published with other ports, e.g. rand_xoshiro). */
Test(learner, the_generator_is_xoshiro128starstar)
{
    const uint32_t want[10] = {11520, 0, 5927040, 70819200, 2031721883, 1637235492, 1287239034,
                               3734860849u, 3729100597u, 4258142804u};
    gl_rng r = {{1, 2, 3, 4}};
    for (int i = 0; i < 10; i++)
        cr_expect_eq(gl_rng_next(&r), want[i], "draw %d", i);
}

/* The initial order is a Fisher-Yates shuffle drawn from the learner's
 * own generator, seeded (seed, stream): for i = n down to 2, swap entry
 * i - 1 with a uniform j below i; n - 1 draws, then (the paper's
 * strategy) the first action is the order's first, with no draw. */
Test(learner, initial_order_is_fisher_yates_from_its_own_generator)
{
    for (uint8_t n = 1; n <= 5; n++)
        for (uint32_t seed = 0; seed < 20; seed++) {
            gl_learner_config c = {GL_STRATEGY_PAPER, 0.1, 0.2, n};
            gl_learner l;
            gl_learner_init(&l, &c, seed, 3);
            gl_rng r;
            gl_rng_seed(&r, seed, 3);
            uint8_t order[GL_MAX_ACTIONS];
            for (uint8_t i = 0; i < n; i++)
                order[i] = i;
            for (uint8_t i = n; i > 1; i--) {
                uint8_t j = (uint8_t)gl_rng_below(&r, i), t = order[i - 1];
                order[i - 1] = order[j];
                order[j] = t;
            }
            for (uint8_t i = 0; i < n; i++)
                cr_assert_eq(l.init_order[i], order[i], "n %d seed %u: entry %d", n, seed, i);
            cr_assert_eq(gl_learner_action(&l), order[0]);
            cr_assert_eq(gl_rng_next(&l.rng), gl_rng_next(&r), "n %d seed %u: the learner drew %s", n, seed,
                         "another number of times than the shuffle's n - 1");
        }
}
