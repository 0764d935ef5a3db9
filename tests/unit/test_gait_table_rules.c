/* Gait tables with expectations that do not come from the code under test
 * (gl_gait_table.h): entry (row, actuator) is entry[row * actuators +
 * actuator], a target is the pose plus the set-point of that entry's
 * action, and blind search keeps its best table on a tie: only a better
 * reward replaces it (a lucky sample stays best). */
#include <criterion/criterion.h>

#include "gl_gait_table.h"

static gl_table_config cfg3x2(gl_strategy s, gl_real epsilon)
{
    gl_table_config c = {
        .learner = {s, 0.1, epsilon, 3},
        .actuators = 2,
        .rows = 3,
        .setpoint = {-0.5, 0.25, 1.0},
        .pose = {0.1, -0.2},
        .team_seed = 5,
    };
    return c;
}

Test(gait_table_rules, targets_are_pose_plus_the_setpoint_of_each_entry)
{
    gl_table_config c = cfg3x2(GL_STRATEGY_PAPER, 0.1);
    gl_gait_table t;
    gl_table_init(&t, &c, 1, 0);
    /* actions set by hand: row r, actuator k plays (r + 2k) mod 3 */
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 2; k++)
            t.entry[r * 2 + k].action = (uint8_t)((r + 2 * k) % 3);
    const double want[3][2] = {{0.1 - 0.5, -0.2 + 1.0}, {0.1 + 0.25, -0.2 - 0.5}, {0.1 + 1.0, -0.2 + 0.25}};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 2; k++) {
            gl_real phase = (gl_real)((r + 0.5) / 3.0);
            cr_expect_float_eq(gl_table_target(&t, &c, (uint8_t)k, phase), want[r][k], 1e-6,
                               "row %d actuator %d", r, k);
            cr_expect_eq(gl_table_choice(&t, &c, (uint8_t)r, (uint8_t)k), (r + 2 * k) % 3);
        }
    cr_expect_eq(gl_table_row(&c, (gl_real)(1.0 / 3.0 + 1e-6)), 1);
    cr_expect_eq(gl_table_row(&c, (gl_real)(1.0 / 3.0 - 1e-6)), 0);
    cr_expect_eq(gl_table_row(&c, -1), 0, "before the start is the first row");
    cr_expect_eq(gl_table_row(&c, 2), 2, "past the end is the last row");
}

Test(gait_table_rules, blind_search_keeps_its_best_on_a_tie)
{
    gl_table_config c = cfg3x2(GL_STRATEGY_BLIND_SEARCH, 1.0); /* a new random table every time */
    gl_gait_table t;
    gl_table_init(&t, &c, 8, 0);
    gl_table_reward(&t, &c, 0.5, 1);
    uint8_t best[6];
    for (int e = 0; e < 6; e++)
        best[e] = t.best[e];
    int differed = 0;
    for (int k = 2; k < 12; k++) {
        for (int e = 0; e < 6; e++)
            differed += t.entry[e].action != best[e];
        gl_table_reward(&t, &c, 0.5, k); /* the same reward: a tie */
        for (int e = 0; e < 6; e++)
            cr_expect_eq(t.best[e], best[e], "a tie replaced the best table (iteration %d)", k);
        cr_expect_eq(t.best_reward, 0.5);
    }
    cr_expect(differed > 0, "setup: the random tables differed from the best");
}

Test(gait_table_rules, blind_search_first_table_is_best_whatever_its_reward)
{
    gl_table_config c = cfg3x2(GL_STRATEGY_BLIND_SEARCH, 1.0);
    gl_gait_table t;
    gl_table_init(&t, &c, 8, 0);
    uint8_t played[6];
    for (int e = 0; e < 6; e++)
        played[e] = t.entry[e].action;
    gl_table_reward(&t, &c, -3.0, 1); /* negative: still the best so far */
    cr_expect(t.has_best);
    cr_expect_eq(t.best_reward, -3.0);
    for (int e = 0; e < 6; e++)
        cr_expect_eq(t.best[e], played[e]);
}

Test(gait_table_rules, blind_search_explores_at_rate_epsilon)
{
    gl_table_config never = cfg3x2(GL_STRATEGY_BLIND_SEARCH, 0.0);
    gl_table_config always = cfg3x2(GL_STRATEGY_BLIND_SEARCH, 1.0);
    gl_table_config some = cfg3x2(GL_STRATEGY_BLIND_SEARCH, 0.25);
    gl_gait_table a, b, s;
    gl_table_init(&a, &never, 2, 0);
    gl_table_init(&b, &always, 2, 0);
    gl_table_init(&s, &some, 2, 0);
    int explored = 0;
    for (int k = 1; k <= 400; k++) {
        gl_table_reward(&a, &never, 1.0, k);
        gl_table_reward(&b, &always, 1.0, k);
        gl_table_reward(&s, &some, 1.0, k);
        cr_expect_eq(a.exploring, 0, "epsilon 0 never explores");
        cr_expect_eq(b.exploring, 1, "epsilon 1 always explores");
        explored += s.exploring;
    }
    /* binomial(400, 0.25): mean 100, sd 8.7; 5 sd either side */
    cr_expect(explored > 56 && explored < 144, "explored %d of 400 at epsilon 0.25", explored);
}
