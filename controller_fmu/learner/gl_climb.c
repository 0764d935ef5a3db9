#include "gl_climb.h"

#define SPSA_ALPHA ((gl_real)0.602) /* Spall's practical exponents */
#define SPSA_GAMMA ((gl_real)0.101)
#define LN2 ((gl_real)0.69314718055994530942)

int gl_climb_config_check(const gl_climb_config *cfg, const char **field)
{
    *field = (unsigned)cfg->method >= GL_CLIMB_COUNT        ? "strategy"
           : cfg->n < 1 || cfg->n > GL_CLIMB_MAX            ? "parameters"
           : !(cfg->sigma > 0 && cfg->sigma <= (gl_real)0.5) ? "sigma"
           : !(cfg->adapt >= 0 && cfg->adapt <= 1)           ? "adapt"
           : !(cfg->step > 0 && cfg->step <= (gl_real)0.5)   ? "step"
           : !(cfg->stability >= 0 && gl_finite(cfg->stability)) ? "stability"
           : cfg->calibrate < 1                              ? "calibrate"
                                                             : NULL;
    return *field ? -1 : 0;
}

bool gl_climb_config_equal(const gl_climb_config *a, const gl_climb_config *b)
{
    return a->method == b->method && a->n == b->n && a->wrap_mask == b->wrap_mask &&
           a->sigma == b->sigma && a->adapt == b->adapt && a->step == b->step &&
           a->stability == b->stability && a->calibrate == b->calibrate;
}

static bool unit(gl_real x)
{
    return x >= 0 && x <= 1; /* false for NaN */
}

static gl_real step_lo(const gl_climb_config *cfg) { return cfg->sigma / 8; }

static gl_real step_hi(const gl_climb_config *cfg)
{
    gl_real hi = 4 * cfg->sigma;
    return hi > (gl_real)0.5 ? (gl_real)0.5 : hi;
}

int gl_climb_state_check(const gl_climb *c, const gl_climb_config *cfg, const char **what)
{
    bool hill = cfg->method == GL_CLIMB_HILL;
    *what = !gl_finite(c->record) || !gl_finite(c->r_plus) || !gl_finite(c->g_sum)
                ? "climb: a reward is not finite"
          : c->pending > 1 || c->has_plus > 1 ? "climb: a flag is not 0 or 1"
          : c->kept < -1 || c->kept > 1       ? "climb: kept is not -1, 0 or 1"
          : c->n_meas > GL_CLIMB_MEAS         ? "climb: too many measurements of the incumbent"
          : c->accepted > c->judged           ? "climb: more candidates kept than judged"
          : hill ? (c->play > GL_PLAY_CANDIDATE ? "climb: not a hill-climbing play"
                    : !(c->s >= step_lo(cfg) && c->s <= step_hi(cfg)) ? "climb: step outside its bounds"
                                                                        : NULL)
                 : (c->play != GL_PLAY_INCUMBENT && c->play != GL_PLAY_PLUS && c->play != GL_PLAY_MINUS
                        ? "climb: not an SPSA play"
                    : !(c->a >= 0 && gl_finite(c->a)) ? "climb: SPSA gain is negative or not finite"
                                                      : NULL);
    for (uint8_t i = 0; !*what && i < cfg->n; i++)
        if (!unit(c->best[i]) || !unit(c->x[i]) || !unit(c->cand[i]))
            *what = "climb: a parameter is outside [0, 1]";
        else if (!hill && c->delta[i] != 1 && c->delta[i] != -1)
            *what = "climb: an SPSA direction is not +-1";
    return *what ? -1 : 0;
}

/* ln x for x >= 1: x = m 2^e with m in [1, 2), ln m = 2 atanh((m - 1) / (m + 1)). */
static gl_real ln_ge1(gl_real x)
{
    int e = 0;
    while (x >= 2)
        x /= 2, e++;
    gl_real t = (x - 1) / (x + 1), t2 = t * t, term = t, ln = 0;
    for (int k = 1; k < 40; k += 2, term *= t2)
        ln += term / (gl_real)k;
    return (gl_real)e * LN2 + 2 * ln;
}

/* e^y: 2^n e^r with r in [0, ln 2); a negative y as 1 / e^-y. */
static gl_real expo(gl_real y)
{
    bool neg = y < 0;
    if (neg)
        y = -y;
    int n = (int)(y / LN2);
    gl_real r = y - (gl_real)n * LN2, ex = 1, term = 1;
    for (int k = 1; k < 25; k++)
        term *= r / (gl_real)k, ex += term;
    while (n-- > 0)
        ex *= 2;
    return neg ? 1 / ex : ex;
}

gl_real gl_pow(gl_real x, gl_real p)
{
    return expo(p * ln_ge1(x));
}

gl_real gl_spsa_c(const gl_climb_config *cfg, uint32_t k)
{
    return cfg->sigma / gl_pow((gl_real)k + 1, SPSA_GAMMA);
}

gl_real gl_spsa_a(const gl_climb *c, const gl_climb_config *cfg, uint32_t j)
{
    return c->a / gl_pow((gl_real)j + 1 + cfg->stability, SPSA_ALPHA);
}

static gl_real bound(const gl_climb_config *cfg, uint8_t i, gl_real u)
{
    if (cfg->wrap_mask & (1u << i)) {
        u -= (gl_real)(int32_t)u; /* |u| < 2 here: one truncation wraps it */
        return u < 0 ? u + 1 : u;
    }
    return u < 0 ? 0 : (u > 1 ? 1 : u);
}

static void copy(gl_real *to, const gl_real *from, uint8_t n)
{
    for (uint8_t i = 0; i < n; i++)
        to[i] = from[i];
}

void gl_climb_init(gl_climb *c, const gl_climb_config *cfg, const gl_real *x0,
                   uint32_t seed, uint32_t stream)
{
    *c = (gl_climb){.kept = -1, .s = cfg->sigma, .play = GL_PLAY_INCUMBENT};
    gl_rng_seed(&c->rng, seed, stream);
    for (uint8_t i = 0; i < cfg->n; i++) {
        c->best[i] = c->cand[i] = c->x[i] = bound(cfg, i, x0[i]);
        c->delta[i] = 1;
    }
}

/* A measurement of the incumbent: a running mean over its last few. */
static void measure(gl_climb *c, gl_real r)
{
    if (c->n_meas < GL_CLIMB_MEAS)
        c->n_meas++;
    c->record += (r - c->record) / (gl_real)c->n_meas;
}

static void hill_judge(gl_climb *c, const gl_climb_config *cfg, gl_real r)
{
    bool better = r > c->record;
    c->judged++;
    c->kept = better;
    if (better) {
        copy(c->best, c->cand, cfg->n);
        c->record = r;
        c->n_meas = 1;
        c->accepted++;
    }
    /* 1/5 rule: e^adapt up on a success, e^(-adapt/4) down on a failure */
    c->s *= expo(better ? cfg->adapt : -cfg->adapt / 4);
    c->s = c->s < step_lo(cfg) ? step_lo(cfg) : (c->s > step_hi(cfg) ? step_hi(cfg) : c->s);
    c->pending = 0;
}

static void spsa_judge(gl_climb *c, const gl_climb_config *cfg, gl_real r)
{
    if (c->play == GL_PLAY_PLUS) {
        c->r_plus = r;
        c->has_plus = 1;
        return;
    }
    gl_real g = (c->r_plus - r) / (2 * gl_spsa_c(cfg, c->k)); /* slope along delta */
    c->kept = c->r_plus > r;
    c->pending = c->has_plus = 0;
    if (c->k < cfg->calibrate) {
        c->g_sum += g < 0 ? -g : g;
        if (++c->k == cfg->calibrate) {
            gl_real mean = c->g_sum / (gl_real)cfg->calibrate;
            if (mean > 0)
                c->a = cfg->step * gl_pow(cfg->stability + 1, SPSA_ALPHA) / mean;
            else /* a flat start (no reward difference at all): calibrate again */
                c->k = 0, c->g_sum = 0;
        }
        return;
    }
    gl_real d = gl_spsa_a(c, cfg, c->k - cfg->calibrate) * g, cap = 2 * cfg->step;
    d = d > cap ? cap : (d < -cap ? -cap : d);
    for (uint8_t i = 0; i < cfg->n; i++)
        c->best[i] = bound(cfg, i, c->best[i] + d * (gl_real)c->delta[i]);
    c->k++;
}

void gl_climb_reward(gl_climb *c, const gl_climb_config *cfg, gl_real reward)
{
    c->n_rewards++;
    if (c->play == GL_PLAY_INCUMBENT)
        measure(c, reward);
    else if (cfg->method == GL_CLIMB_SPSA)
        spsa_judge(c, cfg, reward);
    else
        hill_judge(c, cfg, reward);
}

static void hill_next(gl_climb *c, const gl_climb_config *cfg)
{
    if (!c->pending) {
        for (uint8_t i = 0; i < cfg->n; i++) {
            gl_real d = (2 * gl_rng_unit(&c->rng) - 1) * c->s;
            c->cand[i] = bound(cfg, i, c->best[i] + d);
        }
        c->pending = 1;
    }
    copy(c->x, c->cand, cfg->n);
    c->play = GL_PLAY_CANDIDATE;
}

static void spsa_next(gl_climb *c, const gl_climb_config *cfg)
{
    if (!c->pending) {
        for (uint8_t i = 0; i < cfg->n; i++)
            c->delta[i] = (gl_rng_next(&c->rng) >> 31) ? 1 : -1;
        c->pending = 1;
    }
    int sign = c->has_plus ? -1 : 1;
    gl_real ck = gl_spsa_c(cfg, c->k);
    for (uint8_t i = 0; i < cfg->n; i++)
        c->x[i] = bound(cfg, i, c->best[i] + (gl_real)(sign * c->delta[i]) * ck);
    c->play = sign > 0 ? GL_PLAY_PLUS : GL_PLAY_MINUS;
}

void gl_climb_next(gl_climb *c, const gl_climb_config *cfg, bool evaluate)
{
    if (evaluate || c->n_meas == 0) {
        copy(c->x, c->best, cfg->n);
        c->play = GL_PLAY_INCUMBENT;
    } else if (cfg->method == GL_CLIMB_SPSA) {
        spsa_next(c, cfg);
    } else {
        hill_next(c, cfg);
    }
}
