#include "gl_climb.h"

int gl_climb_config_check(const gl_climb_config *cfg, const char **field)
{
    *field = (unsigned)cfg->method >= GL_CLIMB_COUNT        ? "strategy"
           : cfg->n < 1 || cfg->n > GL_CLIMB_MAX            ? "parameters"
           : !(cfg->sigma > 0 && cfg->sigma <= (gl_real)0.5) ? "sigma"
           : !(cfg->forget >= 0 && cfg->forget <= 1)         ? "forget"
           : !(cfg->gain > 0)                                ? "gain"
                                                             : NULL;
    return *field ? -1 : 0;
}

bool gl_climb_config_equal(const gl_climb_config *a, const gl_climb_config *b)
{
    return a->method == b->method && a->n == b->n && a->wrap_mask == b->wrap_mask &&
           a->sigma == b->sigma && a->forget == b->forget && a->gain == b->gain;
}

static bool unit(gl_real x)
{
    return x >= 0 && x <= 1; /* false for NaN */
}

int gl_climb_state_check(const gl_climb *c, const gl_climb_config *cfg, const char **what)
{
    *what = c->record - c->record != 0 || c->r_plus - c->r_plus != 0 ? "climb: a reward is not finite"
          : c->has_record > 1 || c->half > 1                          ? "climb: a flag is not 0 or 1"
          : c->kept < -1 || c->kept > 1                               ? "climb: kept is not -1, 0 or 1"
                                                                      : NULL;
    for (uint8_t i = 0; !*what && i < cfg->n; i++)
        if (!unit(c->best[i]) || !unit(c->x[i]))
            *what = "climb: a parameter is outside [0, 1]";
        else if (cfg->method == GL_CLIMB_SPSA && c->delta[i] != 1 && c->delta[i] != -1)
            *what = "climb: an SPSA direction is not +-1";
    return *what ? -1 : 0;
}

static gl_real bound(const gl_climb_config *cfg, uint8_t i, gl_real u)
{
    if (cfg->wrap_mask & (1u << i)) {
        u -= (gl_real)(int32_t)u; /* |u| < 2 here: one truncation wraps it */
        return u < 0 ? u + 1 : u;
    }
    return u < 0 ? 0 : (u > 1 ? 1 : u);
}

static void perturb(gl_climb *c, const gl_climb_config *cfg)
{
    for (uint8_t i = 0; i < cfg->n; i++) {
        gl_real d = (2 * gl_rng_unit(&c->rng) - 1) * cfg->sigma;
        c->x[i] = bound(cfg, i, c->best[i] + d);
    }
}

static void spsa_play(gl_climb *c, const gl_climb_config *cfg, int sign)
{
    for (uint8_t i = 0; i < cfg->n; i++)
        c->x[i] = bound(cfg, i, c->best[i] + (gl_real)(sign * c->delta[i]) * cfg->sigma);
}

static void spsa_draw(gl_climb *c, const gl_climb_config *cfg)
{
    for (uint8_t i = 0; i < cfg->n; i++)
        c->delta[i] = (gl_rng_next(&c->rng) >> 31) ? 1 : -1;
    c->half = 0;
    spsa_play(c, cfg, 1);
}

void gl_climb_init(gl_climb *c, const gl_climb_config *cfg, const gl_real *x0,
                   uint32_t seed, uint32_t stream)
{
    *c = (gl_climb){.kept = -1};
    gl_rng_seed(&c->rng, seed, stream);
    for (uint8_t i = 0; i < cfg->n; i++)
        c->best[i] = c->x[i] = bound(cfg, i, x0[i]);
    if (cfg->method == GL_CLIMB_SPSA)
        spsa_draw(c, cfg);
}

static void hill_reward(gl_climb *c, const gl_climb_config *cfg, gl_real r)
{
    if (!c->has_record) {
        c->record = r;
        c->has_record = 1;
    } else if (r > c->record) {
        for (uint8_t i = 0; i < cfg->n; i++)
            c->best[i] = c->x[i];
        c->record = r;
        c->kept = 1;
    } else {
        c->record += cfg->forget * (r - c->record);
        c->kept = 0;
    }
    perturb(c, cfg);
}

static void spsa_reward(gl_climb *c, const gl_climb_config *cfg, gl_real r)
{
    if (c->half == 0) {
        c->r_plus = r;
        c->half = 1;
        spsa_play(c, cfg, -1);
        return;
    }
    gl_real d = c->r_plus - r;
    gl_real step = cfg->gain * d / (2 * cfg->sigma); /* slope estimate along delta */
    step = step > cfg->sigma ? cfg->sigma : (step < -cfg->sigma ? -cfg->sigma : step);
    c->kept = d > 0;
    for (uint8_t i = 0; i < cfg->n; i++)
        c->best[i] = bound(cfg, i, c->best[i] + step * (gl_real)c->delta[i]);
    spsa_draw(c, cfg);
}

void gl_climb_reward(gl_climb *c, const gl_climb_config *cfg, gl_real reward)
{
    c->n_rewards++;
    if (cfg->method == GL_CLIMB_SPSA)
        spsa_reward(c, cfg, reward);
    else
        hill_reward(c, cfg, reward);
}
