/* One learning process: the paper's Algorithm 1 (Christensen, Schultz, Stoy).
 *
 * Stateless epsilon-greedy reinforcement learning with exponential-moving-
 * average action values.  The process is event driven: the caller executes
 * gl_learner_action() for one learning iteration, then reports the shared
 * reward with gl_learner_reward(), which updates Q and picks the next action.
 *
 *   initialise: every action once, in random order, Q[A] = R
 *   loop:       update Q[A] += alpha (R - Q[A])
 *               if max(Q) < R: repeat A            (the paper's heuristic)
 *               else: argmax Q (random tie) with prob. 1-epsilon, else random
 *
 * An iteration without a reward (lost broadcast) is simply not reported: the
 * process keeps its action and its estimates. */
#ifndef GL_LEARNER_H
#define GL_LEARNER_H

#include "gl_config.h"
#include "gl_rng.h"

typedef enum {
    GL_STRATEGY_PAPER = 0,        /* Algorithm 1: repeat when max(Q) < R */
    GL_STRATEGY_ASE = 1,          /* authors' C code: repeat when R > Q[A] */
    GL_STRATEGY_RANDOM = 2,       /* baseline: uniform action every iteration */
    GL_STRATEGY_BLIND_SEARCH = 3, /* baseline over whole gait tables (gl_gait_table.h) */
    GL_STRATEGY_COUNT
} gl_strategy;

/* Immutable settings, shared by every process of a module. */
typedef struct {
    gl_strategy strategy;
    gl_real alpha;       /* smoothing factor, (0, 1] */
    gl_real epsilon;     /* exploration probability, [0, 1]; the paper's 1-epsilon is greedy */
    uint8_t n_actions;   /* 1..GL_MAX_ACTIONS */
} gl_learner_config;

typedef struct {
    gl_real q[GL_MAX_ACTIONS];
    uint8_t init_order[GL_MAX_ACTIONS]; /* random permutation played first */
    uint8_t n_tried;        /* init actions already rewarded */
    uint8_t action;         /* action of the current iteration */
    uint8_t visited_mask;   /* actions whose Q holds a sample */
    uint8_t repeated;       /* 1 if the current action repeats by the heuristic */
    uint32_t n_rewards;
    gl_rng rng;
} gl_learner;

/* Returns 0, or -1 naming the bad field in *field (alpha, epsilon, n_actions,
 * strategy) so the caller can report it. */
int gl_learner_config_check(const gl_learner_config *cfg, const char **field);

/* 1 if both configurations hold the same settings. */
bool gl_learner_config_equal(const gl_learner_config *a, const gl_learner_config *b);
/* Checks that a learner's state (e.g. restored from a saved copy) is one
 * the process can continue from under cfg: every index in range, a
 * permutation as the initial order, finite estimates, a live generator.
 * Returns 0, or -1 with a description of the first fault in *what. */
int gl_learner_state_check(const gl_learner *l, const gl_learner_config *cfg, const char **what);

void gl_learner_init(gl_learner *l, const gl_learner_config *cfg,
                     uint32_t seed, uint32_t stream);
static inline uint8_t gl_learner_action(const gl_learner *l) { return l->action; }
static inline bool gl_learner_initialising(const gl_learner *l, const gl_learner_config *cfg)
{
    return l->n_tried < cfg->n_actions;
}
void gl_learner_reward(gl_learner *l, const gl_learner_config *cfg, gl_real reward);
/* max over visited actions; 0 if none. */
gl_real gl_learner_max_q(const gl_learner *l, const gl_learner_config *cfg);

#endif
