#include "gl_gait_table.h"

static unsigned n_entries(const gl_table_config *cfg)
{
    return (unsigned)cfg->rows * cfg->actuators;
}

int gl_table_config_check(const gl_table_config *cfg, const char **field)
{
    if (gl_learner_config_check(&cfg->learner, field) != 0)
        return -1;
    if (cfg->actuators < 1 || cfg->actuators > GL_MAX_ACTUATORS) {
        *field = "actuators";
        return -1;
    }
    if (cfg->rows < 1 || cfg->rows > GL_MAX_ROWS) {
        *field = "rows";
        return -1;
    }
    return 0;
}

static bool blind_search(const gl_table_config *cfg)
{
    return cfg->learner.strategy == GL_STRATEGY_BLIND_SEARCH;
}

bool gl_table_config_equal(const gl_table_config *a, const gl_table_config *b)
{
    if (!gl_learner_config_equal(&a->learner, &b->learner) || a->actuators != b->actuators ||
        a->rows != b->rows || a->team_seed != b->team_seed)
        return false;
    for (int s = 0; s < GL_MAX_ACTIONS; s++)
        if (a->setpoint[s] != b->setpoint[s])
            return false;
    for (int k = 0; k < GL_MAX_ACTUATORS; k++)
        if (a->pose[k] != b->pose[k])
            return false;
    return true;
}

int gl_table_state_check(const gl_gait_table *t, const gl_table_config *cfg, const char **what)
{
    for (unsigned e = 0; e < n_entries(cfg); e++) {
        if (gl_learner_state_check(&t->entry[e], &cfg->learner, what) != 0)
            return -1;
        if (t->best[e] >= cfg->learner.n_actions) {
            *what = "gait table: best table's choice out of range";
            return -1;
        }
    }
    if (t->has_best > 1 || t->exploring > 1) {
        *what = "gait table: a flag is not 0 or 1";
        return -1;
    }
    if (!gl_finite(t->best_reward)) {
        *what = "gait table: best reward is not a finite number";
        return -1;
    }
    return 0;
}

static void play_random_table(gl_gait_table *t, const gl_table_config *cfg)
{
    for (unsigned e = 0; e < n_entries(cfg); e++)
        t->entry[e].action = (uint8_t)gl_rng_below(&t->entry[e].rng, cfg->learner.n_actions);
    t->exploring = 1;
}

void gl_table_init(gl_gait_table *t, const gl_table_config *cfg,
                   uint32_t seed, uint32_t module_id)
{
    *t = (gl_gait_table){0};
    /* One stream per (module, entry): independent processes from one seed. */
    for (unsigned e = 0; e < n_entries(cfg); e++)
        gl_learner_init(&t->entry[e], &cfg->learner, seed,
                        module_id * GL_MAX_ENTRIES + e);
    if (blind_search(cfg))
        play_random_table(t, cfg);
}

static void blind_search_reward(gl_gait_table *t, const gl_table_config *cfg,
                                gl_real reward, int32_t next_iteration)
{
    unsigned n = n_entries(cfg);
    if (t->exploring && (!t->has_best || reward > t->best_reward)) {
        for (unsigned e = 0; e < n; e++)
            t->best[e] = t->entry[e].action;
        t->best_reward = reward;
        t->has_best = 1;
    }
    uint32_t h = gl_hash32(cfg->team_seed, (uint32_t)next_iteration);
    gl_real u = (gl_real)(h >> 8) * (gl_real)(1.0 / 16777216.0);
    if (u < cfg->learner.epsilon) {
        play_random_table(t, cfg);
    } else {
        for (unsigned e = 0; e < n; e++)
            t->entry[e].action = t->best[e];
        t->exploring = 0;
    }
}

void gl_table_reward(gl_gait_table *t, const gl_table_config *cfg,
                     gl_real reward, int32_t next_iteration)
{
    if (blind_search(cfg)) {
        blind_search_reward(t, cfg, reward, next_iteration);
        return;
    }
    for (unsigned e = 0; e < n_entries(cfg); e++)
        gl_learner_reward(&t->entry[e], &cfg->learner, reward);
}

uint8_t gl_table_choice(const gl_gait_table *t, const gl_table_config *cfg,
                        uint8_t row, uint8_t actuator)
{
    return t->entry[row * cfg->actuators + actuator].action;
}

uint8_t gl_table_row(const gl_table_config *cfg, gl_real phase)
{
    if (!(phase > 0))
        return 0;
    unsigned r = (unsigned)(phase * (gl_real)cfg->rows);
    return (uint8_t)(r < cfg->rows ? r : cfg->rows - 1u);
}

gl_real gl_table_target(const gl_gait_table *t, const gl_table_config *cfg,
                        uint8_t actuator, gl_real phase)
{
    uint8_t c = gl_table_choice(t, cfg, gl_table_row(cfg, phase), actuator);
    return cfg->pose[actuator] + cfg->setpoint[c];
}
