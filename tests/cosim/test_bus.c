/* The modules' links and the reward radio (cs_bus.h) as sim_host/cosim/README.md,
 * "The bus and the log", defines them: a message goes to the module attached
 * at the sender's connector, a message to a free connector is lost, `loss`
 * is the probability that one is lost, `delay_steps` delays delivery by
 * whole communication steps, `baud` serialises the words of one link (6
 * bytes of 10 bits a word), a connector's input holds one word per step and
 * later words wait, `reward_loss` is the probability that a module misses a
 * broadcast, and a withheld module misses every broadcast.  No log: only
 * what reaches the modules is looked at. */
#include <criterion/criterion.h>
#include <math.h>

#include "cosim/cs_bus.h"

#define N 4
#define STEP 50000 /* us: the crawler's communication step */

static cs_bus *bus_with(const cs_links *links, uint64_t seed)
{
    sh_err err;
    cs_bus *b = cs_bus_create(N, links, seed, NULL, &err);
    cr_assert_not_null(b, "%s", err.msg);
    return b;
}

static void deliver(cs_bus *b, int64_t now)
{
    sh_err err;
    cr_assert_eq(cs_bus_deliver(b, now, &err), 0, "%s", err.msg);
}

/* Every word waiting at any connector of any module, taken. */
static int take_all(cs_bus *b, int32_t *last)
{
    int n = 0;
    for (int m = 0; m < N; m++)
        for (int c = 0; c < CS_MAX_CONNECTORS; c++) {
            int32_t w = cs_bus_take_message(b, m, c);
            if (w) {
                n++;
                if (last)
                    *last = w;
            }
        }
    return n;
}

Test(bus, a_message_reaches_the_receivers_connector_once)
{
    cs_links links = {0};
    cs_bus *b = bus_with(&links, 1);
    cs_bus_send(b, 0, STEP, 0, 1, 2, 3, 77);
    cr_expect_eq(cs_bus_take_message(b, 2, 3), 0, "nothing arrives before the bus delivers");
    deliver(b, 0);
    cr_expect_eq(cs_bus_take_message(b, 2, 3), 77);
    cr_expect_eq(cs_bus_take_message(b, 2, 3), 0, "taking a word empties the connector");
    cr_expect_eq(take_all(b, NULL), 0, "no other connector got it");
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

Test(bus, a_message_to_a_free_connector_is_lost)
{
    cs_links links = {0};
    cs_bus *b = bus_with(&links, 1);
    cs_bus_send(b, 0, STEP, 0, 1, -1, -1, 77);
    for (int k = 0; k < 3; k++)
        deliver(b, (int64_t)k * STEP);
    cr_expect_eq(take_all(b, NULL), 0);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

/* One word a step for `n` steps on one link, from the bus's time `*now`
 * on (time only goes forward); returns how many arrived. */
static int delivered_of(cs_bus *b, int64_t *now, int n, uint8_t *pattern)
{
    int got = 0;
    for (int k = 0; k < n; k++, *now += STEP) {
        cs_bus_send(b, *now, STEP, 0, 1, 1, 0, k + 1);
        deliver(b, *now);
        int arrived = cs_bus_take_message(b, 1, 0) == k + 1;
        if (pattern)
            pattern[k] = (uint8_t)arrived;
        got += arrived;
    }
    return got;
}

Test(bus, loss_0_loses_nothing_and_loss_1_everything)
{
    int64_t now = 0;
    cs_links none = {0}, all = {.loss = 1};
    cs_bus *b = bus_with(&none, 1);
    cr_expect_eq(delivered_of(b, &now, 200, NULL), 200);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
    b = bus_with(&all, 1);
    now = 0;
    cr_expect_eq(delivered_of(b, &now, 200, NULL), 0);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

/* loss 0.3 over 4000 words: the number delivered is binomial (n 4000, p
 * 0.7), sd 29; the seeded stream keeps it within 5 sd.  The same seed loses
 * the same words, another seed others. */
Test(bus, loss_is_a_seeded_probability_per_message)
{
    int64_t now = 0;
    enum { M = 4000 };
    static uint8_t a[M], a2[M], c[M];
    cs_links links = {.loss = 0.3};
    cs_bus *b = bus_with(&links, 7);
    int got = delivered_of(b, &now, M, a);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
    double sd = sqrt(M * 0.3 * 0.7);
    cr_expect(fabs(got - 0.7 * M) < 5 * sd, "%d of %d delivered with loss 0.3", got, M);
    b = bus_with(&links, 7);
    now = 0;
    delivered_of(b, &now, M, a2);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
    cr_expect_arr_eq(a, a2, M, "the same seed loses the same messages");
    b = bus_with(&links, 8);
    now = 0;
    delivered_of(b, &now, M, c);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
    cr_expect_arr_neq(a, c, M, "another seed loses other messages");
}

Test(bus, delay_steps_delays_by_whole_communication_steps)
{
    cs_links links = {.delay_steps = 2};
    cs_bus *b = bus_with(&links, 1);
    cs_bus_send(b, 0, STEP, 0, 1, 1, 0, 9);
    deliver(b, 0);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 0, "at 0");
    deliver(b, STEP);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 0, "one step later");
    deliver(b, 2 * STEP - 1);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 0, "just before two steps");
    deliver(b, 2 * STEP);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 9, "two steps later");
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

/* 19200 baud, 60 bits a word: 3125 us each.  Three words sent together on
 * one link arrive 3125, 6250 and 9375 us later; a word on another link of
 * the same module does not wait for them. */
Test(bus, baud_serialises_the_words_of_one_link)
{
    cs_links links = {.baud = 19200};
    cs_bus *b = bus_with(&links, 1);
    for (int k = 1; k <= 3; k++)
        cs_bus_send(b, 0, STEP, 0, 1, 1, 0, k);
    cs_bus_send(b, 0, STEP, 0, 2, 2, 0, 40);
    int64_t due[3] = {3125, 6250, 9375};
    for (int k = 0; k < 3; k++) {
        deliver(b, due[k] - 1);
        cr_expect_eq(cs_bus_take_message(b, 1, 0), 0, "word %d before %lld us", k + 1, (long long)due[k]);
        if (k == 0)
            cr_expect_eq(cs_bus_take_message(b, 2, 0), 0, "the other link's word before 3125 us");
        deliver(b, due[k]);
        cr_expect_eq(cs_bus_take_message(b, 1, 0), k + 1, "word %d at %lld us", k + 1, (long long)due[k]);
        if (k == 0)
            cr_expect_eq(cs_bus_take_message(b, 2, 0), 40, "the other link's word at 3125 us");
    }
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

Test(bus, a_connector_holds_one_word_and_later_words_wait_in_order)
{
    cs_links links = {0};
    cs_bus *b = bus_with(&links, 1);
    cs_bus_send(b, 0, STEP, 0, 1, 1, 0, 5);
    cs_bus_send(b, 0, STEP, 3, 1, 1, 0, 6); /* another sender, the same connector */
    deliver(b, 0);
    deliver(b, STEP); /* the first word not taken: the second still waits */
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 5);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 0, "one word per step");
    deliver(b, 2 * STEP);
    cr_expect_eq(cs_bus_take_message(b, 1, 0), 6);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

Test(bus, set_links_changes_the_model_for_later_messages)
{
    int64_t now = 0;
    cs_links none = {0}, all = {.loss = 1};
    cs_bus *b = bus_with(&none, 1);
    cr_expect_eq(delivered_of(b, &now, 10, NULL), 10);
    cs_bus_set_links(b, &all);
    cr_expect_eq(delivered_of(b, &now, 10, NULL), 0);
    cs_bus_set_links(b, &none);
    cr_expect_eq(delivered_of(b, &now, 10, NULL), 10);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

static const double COM[3] = {0, 0, 0};

Test(bus, every_module_gets_the_broadcast_once_unless_withheld)
{
    cs_links links = {0};
    cs_bus *b = bus_with(&links, 1);
    cs_bus_withhold_reward(b, 2, true);
    cs_bus_reward(b, 7000000, 4, 0.0125, 7.0, COM);
    deliver(b, 7000000);
    for (int m = 0; m < N; m++) {
        int32_t it = -1;
        double r = -1;
        int got = cs_bus_take_reward(b, m, &it, &r);
        if (m == 2) {
            cr_expect_eq(got, 0, "the withheld module got the reward");
            continue;
        }
        cr_expect_eq(got, 1, "module %d", m);
        cr_expect_eq(it, 4);
        cr_expect_eq(r, 0.0125);
        cr_expect_eq(cs_bus_take_reward(b, m, &it, &r), 0, "module %d took it twice", m);
    }
    cs_bus_withhold_reward(b, 2, false);
    cs_bus_reward(b, 14000000, 5, 0.02, 7.0, COM);
    deliver(b, 14000000);
    int32_t it;
    double r;
    cr_expect_eq(cs_bus_take_reward(b, 2, &it, &r), 1, "no longer withheld");
    cr_expect_eq(it, 5);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}

/* reward_loss 1: nobody gets it; 0.5 over 1000 broadcasts to 4 modules:
 * each module misses about half, independently (sd 15.8 a module). */
Test(bus, reward_loss_is_the_probability_that_a_module_misses_a_broadcast)
{
    cs_links all = {.reward_loss = 1}, half = {.reward_loss = 0.5};
    cs_bus *b = bus_with(&all, 1);
    cs_bus_reward(b, 7000000, 1, 0.01, 7.0, COM);
    deliver(b, 7000000);
    int32_t it;
    double r;
    for (int m = 0; m < N; m++)
        cr_expect_eq(cs_bus_take_reward(b, m, &it, &r), 0, "module %d", m);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);

    enum { K = 1000 };
    b = bus_with(&half, 3);
    int got[N] = {0}, all_four = 0;
    for (int k = 0; k < K; k++) {
        cs_bus_reward(b, (int64_t)(k + 1) * 7000000, k + 1, 0.01, 7.0, COM);
        deliver(b, (int64_t)(k + 1) * 7000000);
        int n = 0;
        for (int m = 0; m < N; m++)
            if (cs_bus_take_reward(b, m, &it, &r))
                got[m]++, n++;
        all_four += n == N;
    }
    double sd = sqrt(K * 0.25);
    for (int m = 0; m < N; m++)
        cr_expect(fabs(got[m] - 0.5 * K) < 5 * sd, "module %d got %d of %d", m, got[m], K);
    /* independent: all four get it in 1/16 of the broadcasts (sd 7.7) */
    cr_expect(fabs(all_four - K / 16.0) < 5 * sqrt(K / 16.0 * 15 / 16), "all four in %d", all_four);
    cs_bus_finish(b, CS_LOG_DISCARD, NULL);
}
