#include "gl_learner.h"

int gl_learner_config_check(const gl_learner_config *cfg, const char **field)
{
    if ((unsigned)cfg->strategy >= GL_STRATEGY_COUNT) {
        *field = "strategy";
        return -1;
    }
    if (!(cfg->alpha > 0 && cfg->alpha <= 1)) { /* also rejects NaN */
        *field = "alpha";
        return -1;
    }
    if (!(cfg->epsilon >= 0 && cfg->epsilon <= 1)) {
        *field = "epsilon";
        return -1;
    }
    if (cfg->n_actions < 1 || cfg->n_actions > GL_MAX_ACTIONS) {
        *field = "n_actions";
        return -1;
    }
    return 0;
}

static bool uses_init_phase(const gl_learner_config *cfg)
{
    return cfg->strategy == GL_STRATEGY_PAPER || cfg->strategy == GL_STRATEGY_ASE;
}

bool gl_learner_config_equal(const gl_learner_config *a, const gl_learner_config *b)
{
    return a->strategy == b->strategy && a->alpha == b->alpha && a->epsilon == b->epsilon &&
           a->n_actions == b->n_actions;
}

static int fault(const char **what, const char *text)
{
    *what = text;
    return -1;
}

int gl_learner_state_check(const gl_learner *l, const gl_learner_config *cfg, const char **what)
{
    uint8_t n = cfg->n_actions, seen = 0, all = (uint8_t)((1u << n) - 1u);
    if (l->action >= n)
        return fault(what, "learner: action out of range");
    if (l->n_tried > n)
        return fault(what, "learner: more initial actions tried than exist");
    for (uint8_t i = 0; i < n; i++) {
        if (l->init_order[i] >= n || (seen & (1u << l->init_order[i])))
            return fault(what, "learner: initial order is not a permutation of the actions");
        seen |= (uint8_t)(1u << l->init_order[i]);
    }
    if (l->visited_mask & ~all)
        return fault(what, "learner: estimate marked for an action that does not exist");
    /* The greedy choice needs every action sampled once initialisation is
     * over, and initialisation samples them in init_order. */
    if (uses_init_phase(cfg)) {
        for (uint8_t i = 0; i < l->n_tried; i++)
            if (!(l->visited_mask & (1u << l->init_order[i])))
                return fault(what, "learner: an action tried during initialisation has no estimate");
    }
    if (l->repeated > 1)
        return fault(what, "learner: repeated flag is not 0 or 1");
    for (uint8_t a = 0; a < GL_MAX_ACTIONS; a++)
        if (!gl_finite(l->q[a]))
            return fault(what, "learner: an estimate is not a finite number");
    if (!(l->rng.s[0] | l->rng.s[1] | l->rng.s[2] | l->rng.s[3]))
        return fault(what, "learner: random generator state is all zero");
    return 0;
}

void gl_learner_init(gl_learner *l, const gl_learner_config *cfg,
                     uint32_t seed, uint32_t stream)
{
    *l = (gl_learner){0};
    gl_rng_seed(&l->rng, seed, stream);
    /* Fisher-Yates shuffle of the initial evaluation order. */
    for (uint8_t i = 0; i < cfg->n_actions; i++)
        l->init_order[i] = i;
    for (uint8_t i = cfg->n_actions; i > 1; i--) {
        uint8_t j = (uint8_t)gl_rng_below(&l->rng, i);
        uint8_t t = l->init_order[i - 1];
        l->init_order[i - 1] = l->init_order[j];
        l->init_order[j] = t;
    }
    if (uses_init_phase(cfg))
        l->action = l->init_order[0];
    else
        l->action = (uint8_t)gl_rng_below(&l->rng, cfg->n_actions);
}

gl_real gl_learner_max_q(const gl_learner *l, const gl_learner_config *cfg)
{
    bool any = false;
    gl_real best = 0;
    for (uint8_t a = 0; a < cfg->n_actions; a++) {
        if (!(l->visited_mask & (1u << a)))
            continue;
        if (!any || l->q[a] > best)
            best = l->q[a];
        any = true;
    }
    return best;
}

static uint8_t greedy_action(gl_learner *l, const gl_learner_config *cfg)
{
    gl_real best = gl_learner_max_q(l, cfg);
    uint8_t ties[GL_MAX_ACTIONS];
    uint8_t n = 0;
    for (uint8_t a = 0; a < cfg->n_actions; a++)
        if ((l->visited_mask & (1u << a)) && l->q[a] == best)
            ties[n++] = a;
    return ties[n == 1 ? 0 : gl_rng_below(&l->rng, n)];
}

static uint8_t epsilon_greedy(gl_learner *l, const gl_learner_config *cfg)
{
    if (gl_rng_unit(&l->rng) < cfg->epsilon)
        return (uint8_t)gl_rng_below(&l->rng, cfg->n_actions);
    return greedy_action(l, cfg);
}

static void update_estimate(gl_learner *l, uint8_t a, gl_real reward, gl_real alpha)
{
    if (l->visited_mask & (1u << a)) {
        l->q[a] += alpha * (reward - l->q[a]);
    } else {
        l->q[a] = reward; /* first sample initialises the estimate */
        l->visited_mask |= (uint8_t)(1u << a);
    }
}

void gl_learner_reward(gl_learner *l, const gl_learner_config *cfg, gl_real reward)
{
    uint8_t a = l->action;
    /* The ASE rule compares with the estimate before it absorbs the reward;
     * for alpha < 1 that is the same test as after the update. */
    bool ase_repeat = reward > l->q[a] && (l->visited_mask & (1u << a));
    bool initialising = uses_init_phase(cfg) && gl_learner_initialising(l, cfg);

    update_estimate(l, a, reward, cfg->alpha);
    l->n_rewards++;
    l->repeated = 0;

    if (initialising) {
        l->n_tried++;
        if (l->n_tried < cfg->n_actions) {
            l->action = l->init_order[l->n_tried];
            return;
        }
    }
    switch (cfg->strategy) {
    case GL_STRATEGY_PAPER:
        l->repeated = !initialising && gl_learner_max_q(l, cfg) < reward;
        break;
    case GL_STRATEGY_ASE:
        l->repeated = !initialising && ase_repeat;
        break;
    default:
        break;
    }
    if (l->repeated)
        return;
    if (cfg->strategy == GL_STRATEGY_PAPER || cfg->strategy == GL_STRATEGY_ASE)
        l->action = epsilon_greedy(l, cfg);
    else
        l->action = (uint8_t)gl_rng_below(&l->rng, cfg->n_actions);
}
