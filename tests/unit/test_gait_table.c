/* Gait-table learning: independent entries, shared reward, blind search. */
#include <criterion/criterion.h>

#include "gl_gait_table.h"

static gl_table_config mtran(gl_strategy s, gl_real epsilon)
{
    gl_table_config c = {
        .learner = {s, 0.0333, epsilon, 3},
        .actuators = 2,
        .rows = 5,
        .setpoint = {-0.5, 0, 0.5},
        .pose = {0.1, -0.2},
        .team_seed = 77,
    };
    return c;
}

Test(gait_table, every_entry_is_an_independent_process)
{
    gl_table_config c = mtran(GL_STRATEGY_PAPER, 0.04);
    gl_gait_table t;
    gl_table_init(&t, &c, 1, 4);
    int distinct_orders = 0;
    for (int e = 1; e < 10; e++)
        distinct_orders += t.entry[e].init_order[0] != t.entry[0].init_order[0] ||
                           t.entry[e].init_order[1] != t.entry[0].init_order[1];
    cr_assert_gt(distinct_orders, 0, "entries must not share one random stream");
    /* One reward updates every entry's estimate of its own current choice. */
    uint8_t before[10];
    for (int e = 0; e < 10; e++)
        before[e] = t.entry[e].action;
    gl_table_reward(&t, &c, 0.25, 1);
    for (int e = 0; e < 10; e++) {
        cr_assert_eq(t.entry[e].q[before[e]], 0.25, "entry %d", e);
        cr_assert_eq(t.entry[e].n_rewards, 1);
    }
}

Test(gait_table, modules_get_different_streams)
{
    gl_table_config c = mtran(GL_STRATEGY_PAPER, 0.04);
    gl_gait_table a, b;
    gl_table_init(&a, &c, 1, 0);
    gl_table_init(&b, &c, 1, 1);
    int same = 0;
    for (int e = 0; e < 10; e++)
        same += a.entry[e].rng.s[0] == b.entry[e].rng.s[0];
    cr_assert_eq(same, 0);
}

Test(gait_table, rows_follow_the_phase_and_targets_add_the_pose)
{
    gl_table_config c = mtran(GL_STRATEGY_PAPER, 0.04);
    gl_gait_table t;
    gl_table_init(&t, &c, 2, 0);
    cr_assert_eq(gl_table_row(&c, 0.0), 0);
    cr_assert_eq(gl_table_row(&c, 0.199), 0);
    cr_assert_eq(gl_table_row(&c, 0.2), 1);
    cr_assert_eq(gl_table_row(&c, 0.99), 4);
    cr_assert_eq(gl_table_row(&c, 1.0), 4, "the end of the iteration stays in the last row");
    for (uint8_t r = 0; r < 5; r++)
        for (uint8_t k = 0; k < 2; k++) {
            gl_real phase = (r + 0.5) / 5.0;
            gl_real want = c.pose[k] + c.setpoint[gl_table_choice(&t, &c, r, k)];
            cr_assert_eq(gl_table_target(&t, &c, k, phase), want);
        }
}

Test(gait_table, blind_search_keeps_the_best_random_table)
{
    gl_table_config c = mtran(GL_STRATEGY_BLIND_SEARCH, 0.0); /* never explore after the first */
    gl_gait_table t;
    gl_table_init(&t, &c, 3, 0);
    uint8_t first[10];
    for (int e = 0; e < 10; e++)
        first[e] = t.entry[e].action;
    gl_table_reward(&t, &c, 0.1, 1);
    cr_assert(t.has_best);
    for (int k = 2; k < 20; k++) {
        for (int e = 0; e < 10; e++)
            cr_assert_eq(t.entry[e].action, first[e], "epsilon 0 replays the best table");
        gl_table_reward(&t, &c, 5.0, k); /* a replay never replaces the best */
        cr_assert_eq(t.best_reward, 0.1);
    }
}

Test(gait_table, blind_search_replaces_the_best_only_when_beaten)
{
    gl_table_config c = mtran(GL_STRATEGY_BLIND_SEARCH, 1.0); /* always a new random table */
    gl_gait_table t;
    gl_table_init(&t, &c, 4, 0);
    gl_table_reward(&t, &c, 0.5, 1);
    uint8_t best[10];
    for (int e = 0; e < 10; e++)
        best[e] = t.best[e];
    gl_table_reward(&t, &c, 0.2, 2); /* worse: best unchanged */
    for (int e = 0; e < 10; e++)
        cr_assert_eq(t.best[e], best[e]);
    cr_assert_eq(t.best_reward, 0.5);
    uint8_t played[10];
    for (int e = 0; e < 10; e++)
        played[e] = t.entry[e].action;
    gl_table_reward(&t, &c, 0.9, 3);
    cr_assert_eq(t.best_reward, 0.9);
    for (int e = 0; e < 10; e++)
        cr_assert_eq(t.best[e], played[e]);
}

Test(gait_table, blind_search_modules_agree_without_messages)
{
    gl_table_config c = mtran(GL_STRATEGY_BLIND_SEARCH, 0.5);
    gl_gait_table a, b;
    gl_table_init(&a, &c, 5, 0);
    gl_table_init(&b, &c, 5, 9);
    int explored = 0;
    for (int k = 1; k < 200; k++) {
        gl_real r = (gl_real)(k % 7);
        gl_table_reward(&a, &c, r, k);
        gl_table_reward(&b, &c, r, k);
        cr_assert_eq(a.exploring, b.exploring, "iteration %d", k);
        explored += a.exploring;
    }
    cr_assert(explored > 60 && explored < 140, "explored %d of 199 with epsilon 0.5", explored);
}

Test(gait_table, config_check)
{
    const char *field = NULL;
    gl_table_config c = mtran(GL_STRATEGY_PAPER, 0.04);
    cr_assert_eq(gl_table_config_check(&c, &field), 0);
    c.rows = 0;
    cr_assert_eq(gl_table_config_check(&c, &field), -1);
    cr_assert_str_eq(field, "rows");
    c = mtran(GL_STRATEGY_PAPER, 0.04);
    c.actuators = GL_MAX_ACTUATORS + 1;
    cr_assert_eq(gl_table_config_check(&c, &field), -1);
    cr_assert_str_eq(field, "actuators");
    c = mtran(GL_STRATEGY_PAPER, 0.04);
    c.learner.n_actions = 0;
    cr_assert_eq(gl_table_config_check(&c, &field), -1);
    cr_assert_str_eq(field, "n_actions");
}
