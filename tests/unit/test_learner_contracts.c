/* The learner core's contracts as its headers state them, at every
 * boundary: each configuration check accepts both ends of each documented
 * range and refuses just outside them on both sides, naming the field;
 * each configuration equality tells a change of any single field; each
 * state check (the guard of a restored FMU state) accepts the documented
 * values of every field and refuses the first one outside.  Expectations
 * are the headers' ranges (gl_learner.h, gl_gait_table.h, gl_climb.h,
 * gl_cpg.h), not values read from the code. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "gl_climb.h"
#include "gl_cpg.h"
#include "gl_gait_table.h"
#include "gl_learner.h"

static const gl_real TINY = (gl_real)1e-6;

static gl_learner_config learner_cfg(void)
{
    return (gl_learner_config){GL_STRATEGY_PAPER, (gl_real)0.1, (gl_real)0.2, 3};
}

#define EXPECT_CHECK(check, cfg, ok, name)                                                 \
    do {                                                                                   \
        const char *field_ = NULL;                                                         \
        int rc_ = check(&(cfg), &field_);                                                  \
        if (ok)                                                                            \
            cr_expect_eq(rc_, 0, "%s: refused (%s)", #cfg " " name, field_ ? field_ : ""); \
        else {                                                                             \
            cr_expect_eq(rc_, -1, "%s: accepted", #cfg " " name);                          \
            cr_expect(field_ && strcmp(field_, name) == 0, "%s: names %s", name,           \
                      field_ ? field_ : "nothing");                                        \
        }                                                                                  \
    } while (0)

Test(contracts, learner_config_ranges)
{
    struct { gl_real alpha, epsilon; int n; gl_strategy s; int ok; const char *field; } cases[] = {
        {TINY, 0, 1, GL_STRATEGY_PAPER, 1, ""},  {1, 1, GL_MAX_ACTIONS, GL_STRATEGY_BLIND_SEARCH, 1, ""},
        {0, 0.2, 3, GL_STRATEGY_PAPER, 0, "alpha"}, {1 + TINY, 0.2, 3, GL_STRATEGY_PAPER, 0, "alpha"},
        {-TINY, 0.2, 3, GL_STRATEGY_PAPER, 0, "alpha"}, {NAN, 0.2, 3, GL_STRATEGY_PAPER, 0, "alpha"},
        {0.1, -TINY, 3, GL_STRATEGY_PAPER, 0, "epsilon"}, {0.1, 1 + TINY, 3, GL_STRATEGY_PAPER, 0, "epsilon"},
        {0.1, NAN, 3, GL_STRATEGY_PAPER, 0, "epsilon"},
        {0.1, 0.2, 0, GL_STRATEGY_PAPER, 0, "n_actions"},
        {0.1, 0.2, GL_MAX_ACTIONS + 1, GL_STRATEGY_PAPER, 0, "n_actions"},
        {0.1, 0.2, 3, GL_STRATEGY_COUNT, 0, "strategy"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gl_learner_config c = {cases[i].s, cases[i].alpha, cases[i].epsilon, (uint8_t)cases[i].n};
        const char *field = NULL;
        int rc = gl_learner_config_check(&c, &field);
        cr_expect_eq(rc, cases[i].ok ? 0 : -1, "case %zu", i);
        if (!cases[i].ok)
            cr_expect(field && !strcmp(field, cases[i].field), "case %zu names %s, not %s", i,
                      cases[i].field, field ? field : "nothing");
    }
}

Test(contracts, learner_config_equality_sees_every_field)
{
    gl_learner_config a = learner_cfg(), b = a;
    cr_expect(gl_learner_config_equal(&a, &b));
    b = a, b.strategy = GL_STRATEGY_ASE;
    cr_expect(!gl_learner_config_equal(&a, &b), "strategy");
    b = a, b.alpha = (gl_real)0.11;
    cr_expect(!gl_learner_config_equal(&a, &b), "alpha");
    b = a, b.epsilon = (gl_real)0.21;
    cr_expect(!gl_learner_config_equal(&a, &b), "epsilon");
    b = a, b.n_actions = 4;
    cr_expect(!gl_learner_config_equal(&a, &b), "n_actions");
}

static gl_table_config table_cfg(void)
{
    gl_table_config c;
    memset(&c, 0, sizeof c);
    c.learner = learner_cfg();
    c.actuators = 2;
    c.rows = 4;
    c.team_seed = 9;
    return c;
}

Test(contracts, table_config_ranges)
{
    gl_table_config c = table_cfg();
    EXPECT_CHECK(gl_table_config_check, c, 1, "");
    c.rows = 1, c.actuators = 1;
    EXPECT_CHECK(gl_table_config_check, c, 1, "");
    c.rows = GL_MAX_ROWS, c.actuators = GL_MAX_ACTUATORS;
    EXPECT_CHECK(gl_table_config_check, c, 1, "");
    c = table_cfg(), c.rows = 0;
    EXPECT_CHECK(gl_table_config_check, c, 0, "rows");
    c.rows = GL_MAX_ROWS + 1;
    EXPECT_CHECK(gl_table_config_check, c, 0, "rows");
    c = table_cfg(), c.actuators = 0;
    EXPECT_CHECK(gl_table_config_check, c, 0, "actuators");
    c.actuators = GL_MAX_ACTUATORS + 1;
    EXPECT_CHECK(gl_table_config_check, c, 0, "actuators");
    c = table_cfg(), c.learner.alpha = 0;
    EXPECT_CHECK(gl_table_config_check, c, 0, "alpha");
}

Test(contracts, table_config_equality_sees_every_field)
{
    gl_table_config a = table_cfg(), b = a;
    cr_expect(gl_table_config_equal(&a, &b));
    b = a, b.learner.alpha = (gl_real)0.5;
    cr_expect(!gl_table_config_equal(&a, &b), "learner");
    b = a, b.actuators = 3;
    cr_expect(!gl_table_config_equal(&a, &b), "actuators");
    b = a, b.rows = 5;
    cr_expect(!gl_table_config_equal(&a, &b), "rows");
    b = a, b.team_seed = 10;
    cr_expect(!gl_table_config_equal(&a, &b), "team_seed");
    for (int s = 0; s < GL_MAX_ACTIONS; s++) {
        b = a, b.setpoint[s] = (gl_real)0.5;
        cr_expect(!gl_table_config_equal(&a, &b), "setpoint %d", s);
    }
    for (int k = 0; k < GL_MAX_ACTUATORS; k++) {
        b = a, b.pose[k] = (gl_real)0.5;
        cr_expect(!gl_table_config_equal(&a, &b), "pose %d", k);
    }
}

static gl_climb_config climb_cfg(gl_climb_method m)
{
    return (gl_climb_config){.method = m, .n = 3, .wrap_mask = 0x4, .sigma = (gl_real)0.1, .adapt = (gl_real)0.2,
                             .step = (gl_real)0.02, .stability = 20, .calibrate = 3};
}

Test(contracts, climb_config_ranges)
{
    gl_climb_config c = climb_cfg(GL_CLIMB_HILL);
    EXPECT_CHECK(gl_climb_config_check, c, 1, "");
    c.n = 1, c.sigma = (gl_real)0.5, c.adapt = 0, c.step = (gl_real)0.5, c.stability = 0, c.calibrate = 1;
    EXPECT_CHECK(gl_climb_config_check, c, 1, "");
    c.n = GL_CLIMB_MAX, c.sigma = TINY, c.adapt = 1, c.step = TINY, c.calibrate = 255;
    EXPECT_CHECK(gl_climb_config_check, c, 1, "");
    c = climb_cfg(GL_CLIMB_HILL), c.method = GL_CLIMB_COUNT;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "strategy");
    c = climb_cfg(GL_CLIMB_HILL), c.n = 0;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "parameters");
    c.n = GL_CLIMB_MAX + 1;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "parameters");
    c = climb_cfg(GL_CLIMB_HILL), c.sigma = 0;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "sigma");
    c.sigma = (gl_real)0.5 + TINY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "sigma");
    c = climb_cfg(GL_CLIMB_HILL), c.adapt = -TINY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "adapt");
    c.adapt = 1 + TINY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "adapt");
    c = climb_cfg(GL_CLIMB_SPSA), c.step = 0;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "step");
    c.step = (gl_real)0.5 + TINY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "step");
    c = climb_cfg(GL_CLIMB_SPSA), c.stability = -TINY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "stability");
    c.stability = INFINITY;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "stability");
    c = climb_cfg(GL_CLIMB_SPSA), c.calibrate = 0;
    EXPECT_CHECK(gl_climb_config_check, c, 0, "calibrate");
}

Test(contracts, climb_config_equality_sees_every_field)
{
    gl_climb_config a = climb_cfg(GL_CLIMB_SPSA), b = a;
    cr_expect(gl_climb_config_equal(&a, &b));
    b = a, b.method = GL_CLIMB_HILL;
    cr_expect(!gl_climb_config_equal(&a, &b), "method");
    b = a, b.n = 4;
    cr_expect(!gl_climb_config_equal(&a, &b), "n");
    b = a, b.wrap_mask = 0x5;
    cr_expect(!gl_climb_config_equal(&a, &b), "wrap_mask");
    b = a, b.sigma = (gl_real)0.2;
    cr_expect(!gl_climb_config_equal(&a, &b), "sigma");
    b = a, b.adapt = (gl_real)0.6;
    cr_expect(!gl_climb_config_equal(&a, &b), "adapt");
    b = a, b.step = (gl_real)0.03;
    cr_expect(!gl_climb_config_equal(&a, &b), "step");
    b = a, b.stability = 21;
    cr_expect(!gl_climb_config_equal(&a, &b), "stability");
    b = a, b.calibrate = 4;
    cr_expect(!gl_climb_config_equal(&a, &b), "calibrate");
}

static gl_climb climb_state(const gl_climb_config *cfg)
{
    gl_real x0[GL_CLIMB_MAX] = {(gl_real)0.2, (gl_real)0.5, (gl_real)0.8};
    gl_climb c;
    gl_climb_init(&c, cfg, x0, 7, 1);
    return c;
}

#define EXPECT_STATE(c, cfg, ok, label)                                                    \
    do {                                                                                   \
        const char *what_ = NULL;                                                          \
        int rc_ = gl_climb_state_check(&(c), &(cfg), &what_);                              \
        cr_expect_eq(rc_, (ok) ? 0 : -1, "%s: %s", label, what_ ? what_ : "accepted");     \
    } while (0)

Test(contracts, climb_state_check_takes_each_documented_value_and_no_other)
{
    gl_climb_config h = climb_cfg(GL_CLIMB_HILL), s = climb_cfg(GL_CLIMB_SPSA);
    gl_climb c = climb_state(&h);
    EXPECT_STATE(c, h, 1, "a fresh hill climber");
    for (int k = -1; k <= 1; k++) {
        c = climb_state(&h), c.kept = (int8_t)k;
        EXPECT_STATE(c, h, 1, "kept -1, 0 or 1");
    }
    c = climb_state(&h), c.kept = 2;
    EXPECT_STATE(c, h, 0, "kept 2");
    c.kept = -2;
    EXPECT_STATE(c, h, 0, "kept -2");
    c = climb_state(&h), c.pending = 1, c.has_plus = 1, c.n_meas = GL_CLIMB_MEAS, c.play = GL_PLAY_CANDIDATE;
    EXPECT_STATE(c, h, 1, "flags at 1, measurements full, a candidate playing");
    c.pending = 2;
    EXPECT_STATE(c, h, 0, "pending 2");
    c = climb_state(&h), c.has_plus = 2;
    EXPECT_STATE(c, h, 0, "has_plus 2");
    c = climb_state(&h), c.n_meas = GL_CLIMB_MEAS + 1;
    EXPECT_STATE(c, h, 0, "too many measurements");
    c = climb_state(&h), c.play = GL_PLAY_PLUS;
    EXPECT_STATE(c, h, 0, "an SPSA play in hill climbing");
    c = climb_state(&h), c.accepted = 2, c.judged = 1;
    EXPECT_STATE(c, h, 0, "more kept than judged");
    c = climb_state(&h), c.s = h.sigma / 8;
    EXPECT_STATE(c, h, 1, "step at its lower bound");
    c.s = 4 * h.sigma;
    EXPECT_STATE(c, h, 1, "step at its upper bound");
    c.s = 4 * h.sigma + TINY;
    EXPECT_STATE(c, h, 0, "step above its bound");
    c.s = h.sigma / 8 - TINY;
    EXPECT_STATE(c, h, 0, "step below its bound");
    c = climb_state(&h), c.record = INFINITY;
    EXPECT_STATE(c, h, 0, "record infinite");
    c = climb_state(&h), c.r_plus = NAN;
    EXPECT_STATE(c, h, 0, "r_plus NaN");
    c = climb_state(&h), c.g_sum = NAN;
    EXPECT_STATE(c, h, 0, "g_sum NaN");
    for (int i = 0; i < h.n; i++) {
        c = climb_state(&h), c.best[i] = 0, c.x[i] = 1, c.cand[i] = 1;
        EXPECT_STATE(c, h, 1, "parameters at 0 and 1");
        c.best[i] = -TINY;
        EXPECT_STATE(c, h, 0, "best below 0");
        c = climb_state(&h), c.x[i] = 1 + TINY;
        EXPECT_STATE(c, h, 0, "x above 1");
        c = climb_state(&h), c.cand[i] = -TINY;
        EXPECT_STATE(c, h, 0, "candidate below 0");
    }
    c = climb_state(&s);
    EXPECT_STATE(c, s, 1, "a fresh SPSA learner");
    c.delta[1] = 0;
    EXPECT_STATE(c, s, 0, "an SPSA direction 0");
    c = climb_state(&s), c.delta[0] = 1, c.delta[1] = -1;
    EXPECT_STATE(c, s, 1, "directions +-1");
    for (int p = GL_PLAY_INCUMBENT; p <= GL_PLAY_MINUS; p++) {
        c = climb_state(&s), c.play = (uint8_t)p;
        EXPECT_STATE(c, s, p != GL_PLAY_CANDIDATE, "SPSA plays the incumbent, + or -");
    }
    c = climb_state(&s), c.a = -TINY;
    EXPECT_STATE(c, s, 0, "a negative gain");
    c.a = INFINITY;
    EXPECT_STATE(c, s, 0, "an infinite gain");
}

static gl_cpg_config cpg_cfg(void)
{
    gl_cpg_config c;
    memset(&c, 0, sizeof c);
    c.actuators = 2;
    c.connectors = 4;
    c.frequency = (gl_real)0.5;
    c.coupling = (gl_real)1.0;
    c.window = (gl_real)2.0;
    c.every = 5;
    for (int k = 0; k < GL_MAX_ACTUATORS; k++)
        c.lo[k] = -1, c.hi[k] = 1, c.off_lo[k] = (gl_real)-0.5, c.off_hi[k] = (gl_real)0.5;
    return c;
}

Test(contracts, cpg_config_ranges_and_equality)
{
    gl_cpg_config c = cpg_cfg();
    EXPECT_CHECK(gl_cpg_config_check, c, 1, "");
    c.actuators = 1, c.connectors = 0, c.coupling = 0, c.every = 1;
    EXPECT_CHECK(gl_cpg_config_check, c, 1, "");
    c.actuators = GL_MAX_ACTUATORS, c.connectors = GL_MAX_CONNECTORS;
    EXPECT_CHECK(gl_cpg_config_check, c, 1, "");
    c = cpg_cfg(), c.actuators = 0;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "actuators");
    c.actuators = GL_MAX_ACTUATORS + 1;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "actuators");
    c = cpg_cfg(), c.connectors = GL_MAX_CONNECTORS + 1;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "connectors");
    c = cpg_cfg(), c.frequency = 0;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "frequency");
    c = cpg_cfg(), c.coupling = -TINY;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "coupling");
    c = cpg_cfg(), c.window = 0;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "window");
    c = cpg_cfg(), c.every = 0;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "phase_every");
    c = cpg_cfg(), c.lo[1] = c.hi[1];
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "limits");
    c = cpg_cfg(), c.off_lo[1] = c.lo[1], c.off_hi[1] = c.hi[1];
    EXPECT_CHECK(gl_cpg_config_check, c, 1, "");
    c.off_lo[1] = c.lo[1] - TINY;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "offset_range");
    c = cpg_cfg(), c.off_hi[1] = c.hi[1] + TINY;
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "offset_range");
    c = cpg_cfg(), c.off_hi[1] = c.off_lo[1];
    EXPECT_CHECK(gl_cpg_config_check, c, 0, "offset_range");

    gl_cpg_config a = cpg_cfg(), b = a;
    cr_expect(gl_cpg_config_equal(&a, &b));
    b = a, b.actuators = 3;
    cr_expect(!gl_cpg_config_equal(&a, &b), "actuators");
    b = a, b.connectors = 3;
    cr_expect(!gl_cpg_config_equal(&a, &b), "connectors");
    b = a, b.frequency = (gl_real)0.6;
    cr_expect(!gl_cpg_config_equal(&a, &b), "frequency");
    b = a, b.coupling = (gl_real)1.5;
    cr_expect(!gl_cpg_config_equal(&a, &b), "coupling");
    b = a, b.window = (gl_real)2.5;
    cr_expect(!gl_cpg_config_equal(&a, &b), "window");
    b = a, b.every = 6;
    cr_expect(!gl_cpg_config_equal(&a, &b), "every");
    for (int k = 0; k < GL_MAX_ACTUATORS; k++) {
        b = a, b.lo[k] = (gl_real)-0.5;
        cr_expect(!gl_cpg_config_equal(&a, &b), "lo %d", k);
        b = a, b.hi[k] = (gl_real)0.5;
        cr_expect(!gl_cpg_config_equal(&a, &b), "hi %d", k);
        b = a, b.off_lo[k] = (gl_real)-0.25;
        cr_expect(!gl_cpg_config_equal(&a, &b), "off_lo %d", k);
        b = a, b.off_hi[k] = (gl_real)0.25;
        cr_expect(!gl_cpg_config_equal(&a, &b), "off_hi %d", k);
    }
}

static gl_learner learner_state(const gl_learner_config *cfg)
{
    gl_learner l;
    gl_learner_init(&l, cfg, 5, 2);
    return l;
}

Test(contracts, learner_state_check_field_by_field)
{
    gl_learner_config cfg = learner_cfg();
    const char *what;
    gl_learner l = learner_state(&cfg);
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), 0, "a fresh learner");
    l.action = 2;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), 0, "the last action");
    l.action = 3;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "action = n_actions");
    l = learner_state(&cfg), l.n_tried = 3, l.visited_mask = 7;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), 0, "all tried: %s", what);
    l.n_tried = 4;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "more tried than actions");
    l = learner_state(&cfg), l.visited_mask = 8;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "an estimate of action 3 of 3");
    l = learner_state(&cfg), l.n_tried = 1, l.visited_mask = 0;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "a tried action without its estimate");
    l = learner_state(&cfg), l.repeated = 1;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), 0, "repeated 1");
    l.repeated = 2;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "repeated 2");
    l = learner_state(&cfg), l.init_order[0] = l.init_order[1];
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "a repeated initial action");
    l = learner_state(&cfg), l.init_order[2] = 3;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "an initial action out of range");
    for (int a = 0; a < GL_MAX_ACTIONS; a++) {
        l = learner_state(&cfg), l.q[a] = NAN;
        cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "q[%d] NaN", a);
    }
    l = learner_state(&cfg), memset(&l.rng, 0, sizeof l.rng);
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), -1, "a dead generator");
    l = learner_state(&cfg), l.rng.s[0] = 0, l.rng.s[1] = 0, l.rng.s[2] = 0, l.rng.s[3] = 1;
    cr_expect_eq(gl_learner_state_check(&l, &cfg, &what), 0, "one live word is enough");
}

Test(contracts, table_state_check_field_by_field)
{
    gl_table_config cfg = table_cfg();
    gl_gait_table t;
    const char *what;
    gl_table_init(&t, &cfg, 3, 1);
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), 0, "a fresh table: %s", what);
    t.has_best = 1, t.exploring = 1;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), 0, "flags at 1: %s", what);
    t.has_best = 2;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), -1, "has_best 2");
    gl_table_init(&t, &cfg, 3, 1), t.exploring = 2;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), -1, "exploring 2");
    gl_table_init(&t, &cfg, 3, 1), t.best_reward = INFINITY;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), -1, "best reward infinite");
    unsigned last = (unsigned)cfg.rows * cfg.actuators - 1;
    gl_table_init(&t, &cfg, 3, 1), t.best[last] = (uint8_t)(cfg.learner.n_actions - 1);
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), 0, "the last entry's last action");
    t.best[last] = cfg.learner.n_actions;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), -1, "the last entry's choice out of range");
    gl_table_init(&t, &cfg, 3, 1), t.entry[last].repeated = 2;
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), -1, "the last entry's learner is checked");
    gl_table_init(&t, &cfg, 3, 1), t.entry[last + 1].repeated = 2; /* not used under cfg */
    cr_expect_eq(gl_table_state_check(&t, &cfg, &what), 0, "an unused entry is not: %s", what);
}
