/* The iteration clock: reward boundaries, SYNC from neighbours, timeouts. */
#include <criterion/criterion.h>

#include "gl_iteration.h"

static const gl_iteration_config cfg = {7.0, 0.2};
static const int32_t none[8] = {0};

Test(iteration, message_word_round_trip)
{
    int32_t m = GL_MSG(GL_MSG_SYNC, 123456);
    cr_assert_eq(GL_MSG_TYPE(m), GL_MSG_SYNC);
    cr_assert_eq(GL_MSG_PAYLOAD(m), 123456);
    cr_assert_neq(m, 0, "a SYNC for iteration 0 must not read as 'no message'");
    cr_assert_neq(GL_MSG(GL_MSG_SYNC, 0), 0);
}

Test(iteration, reward_ends_the_iteration_it_names)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 3.5, 3.5, 0, none, 8), GL_BOUNDARY_NONE);
    cr_assert_float_eq(gl_iteration_phase(&it, &cfg, 3.5), 0.5, 1e-12);
    cr_assert_eq(gl_iteration_message(&it), 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.0, 7.0, 1, none, 8), GL_BOUNDARY_REWARD);
    cr_assert_eq(it.iteration, 1);
    cr_assert_eq(gl_iteration_message(&it), GL_MSG(GL_MSG_SYNC, 1), "a new iteration is announced");
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.05, 7.05, 1, none, 8), GL_BOUNDARY_NONE,
                 "the same reward held on the input is not a second boundary");
    cr_assert_eq(gl_iteration_message(&it), 0, "the announcement lasts one step");
}

Test(iteration, lost_reward_is_recovered_from_a_neighbour)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    int32_t msgs[8] = {0};
    msgs[3] = GL_MSG(GL_MSG_SYNC, 1);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.05, 7.05, 0, msgs, 8), GL_BOUNDARY_NO_REWARD);
    cr_assert_eq(it.iteration, 1);
    cr_assert_float_eq(it.start, 7.05, 1e-12);
    cr_assert_eq(gl_iteration_message(&it), GL_MSG(GL_MSG_SYNC, 1), "and relayed");
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.10, 7.10, 0, msgs, 8), GL_BOUNDARY_NONE,
                 "a SYNC for the current iteration is no boundary");
    /* The late reward for iteration 0 must not be learned from any more. */
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.15, 7.15, 1, none, 8), GL_BOUNDARY_NONE);
}

Test(iteration, connectors_beyond_the_count_are_ignored)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    int32_t msgs[8] = {0};
    msgs[7] = GL_MSG(GL_MSG_SYNC, 1);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 1.0, 1.0, 0, msgs, 6), GL_BOUNDARY_NONE);
}

Test(iteration, silence_starts_the_next_iteration_on_schedule)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 8.3, 8.3, 0, none, 8), GL_BOUNDARY_NONE);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 8.4, 8.4, 0, none, 8), GL_BOUNDARY_NO_REWARD);
    cr_assert_eq(it.iteration, 1);
    cr_assert_float_eq(it.start, 7.0, 1e-12, "placed where the boundary should have been");
    cr_assert_float_eq(gl_iteration_phase(&it, &cfg, 10.5), 0.5, 1e-12);
}

Test(iteration, a_module_that_fell_behind_catches_up)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 21.0, 21.0, 3, none, 8), GL_BOUNDARY_REWARD);
    cr_assert_eq(it.iteration, 3);
    int32_t msgs[8] = {GL_MSG(GL_MSG_SYNC, 9)};
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 21.1, 21.1, 3, msgs, 8), GL_BOUNDARY_NO_REWARD);
    cr_assert_eq(it.iteration, 9);
}

Test(iteration, phase_is_clipped)
{
    gl_iteration it;
    gl_iteration_init(&it, 2.0);
    cr_assert_eq(gl_iteration_phase(&it, &cfg, 1.0), 0);
    cr_assert_eq(gl_iteration_phase(&it, &cfg, 100.0), 1);
}

Test(iteration, a_count_of_zero_is_no_reward)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    /* What a master sends on an input it has no value for. */
    for (int k = 0; k < 100; k++)
        cr_assert_eq(gl_iteration_tick(&it, &cfg, k * 0.05, (k + 1) * 0.05, 0, none, 8),
                     GL_BOUNDARY_NONE, "step %d", k);
    cr_assert_eq(it.iteration, 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.0, 7.05, 1, none, 8), GL_BOUNDARY_REWARD);
    cr_assert_eq(it.iteration, 1);
}

Test(iteration, a_timeout_inside_a_step_is_taken_by_its_end)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    /* The boundary due at 8.4 s lies inside the step 8.37..8.42: the state
     * after it is the one for 8.42, as after steps ending at 8.4 and 8.42. */
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 8.32, 8.37, 0, none, 8), GL_BOUNDARY_NONE);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 8.37, 8.42, 0, none, 8), GL_BOUNDARY_NO_REWARD);
    cr_assert_eq(it.iteration, 1);
    cr_assert_float_eq(it.start, 7.0, 1e-12);
}

Test(iteration, a_long_step_takes_every_boundary_inside_it)
{
    gl_iteration it;
    gl_iteration_init(&it, 0);
    /* Steps of 4.3 T, no reward or SYNC: boundary j noticed at
     * (j + 1.2) T, all taken by the end of the step they fall in, each
     * placed at (j + 1) T. */
    int32_t expect[] = {4, 8, 12, 16};
    for (int k = 0; k < 4; k++) {
        gl_boundary b = gl_iteration_tick(&it, &cfg, (gl_real)(k * 4.3 * 7.0),
                                          (gl_real)((k + 1) * 4.3 * 7.0), 0, none, 8);
        cr_assert_eq(it.iteration, expect[k], "step %d: iteration %d", k, (int)it.iteration);
        cr_assert_eq(b, GL_BOUNDARY_NO_REWARD);
        cr_assert_float_eq(it.start, 7.0 * expect[k], 1e-9);
    }
    /* A reward at the start of a long step, then the timeouts within it. */
    gl_iteration_init(&it, 0);
    cr_assert_eq(gl_iteration_tick(&it, &cfg, 7.0, 7.0 + 3 * 7.0, 1, none, 8), GL_BOUNDARY_REWARD);
    cr_assert_eq(it.iteration, 3, "the reward at 7 s, then timeouts for 14 and 21 s (noticed at 15.4 and 22.4 s)");
    /* The count saturates rather than overflowing. */
    it.iteration = INT32_MAX - 1;
    gl_iteration_tick(&it, &cfg, (gl_real)1e12, (gl_real)1e12, 0, none, 8);
    cr_assert_eq(it.iteration, INT32_MAX);
    const char *what = NULL;
    cr_assert_eq(gl_iteration_state_check(&it, &what), 0, "%s", what);
}
