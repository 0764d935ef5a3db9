/* Distributed parameter learning from the one shared reward: stochastic
 * hill climbing and an SPSA-style gradient step.
 *
 * Each module runs one gl_climb over its own parameters only, normalised
 * to [0, 1] (circular parameters such as a phase wrap around instead of
 * being clipped).  There is no central optimiser: every module perturbs
 * its own vector with its own generator and decides from the reward that
 * all modules receive.  Event driven like gl_learner: the caller plays
 * gl_climb_params() for one iteration and reports its reward; an
 * iteration without a reward is not reported (the vector keeps playing).
 *
 * Hill climbing (GL_CLIMB_HILL):
 *   iteration 0 plays the start vector; its reward is the first record;
 *   then each iteration plays best + U(-sigma, sigma) per parameter, and
 *   on its reward R: R > record  -> keep it (best = it, record = R);
 *                    otherwise   -> revert, and the record fades toward R
 *                                   by `forget`, so a lucky noisy sample
 *                                   does not stay best for ever.
 *
 * SPSA (GL_CLIMB_SPSA), one two-sided gradient estimate per two iterations:
 *   draw delta in {-1, +1}^n; play x + sigma delta, then x - sigma delta;
 *   with the gradient estimate g = (R+ - R-) / (2 sigma) along delta, step
 *   x_i += clip(gain g, +-sigma) delta_i: a step never exceeds the
 *   perturbation, and shrinks with the measured slope near an optimum. */
#ifndef GL_CLIMB_H
#define GL_CLIMB_H

#include "gl_config.h"
#include "gl_rng.h"

#define GL_CLIMB_MAX 12 /* parameters of one module (3 per actuator) */

typedef enum { GL_CLIMB_HILL = 0, GL_CLIMB_SPSA = 1, GL_CLIMB_COUNT } gl_climb_method;

typedef struct {
    gl_climb_method method;
    uint8_t n;           /* parameters, 1..GL_CLIMB_MAX */
    uint16_t wrap_mask;  /* bit i set: parameter i is circular */
    gl_real sigma;       /* perturbation size, (0, 0.5] */
    gl_real forget;      /* hill: [0, 1] */
    gl_real gain;        /* spsa: > 0, parameter units per unit of reward slope */
} gl_climb_config;

typedef struct {
    gl_real best[GL_CLIMB_MAX]; /* hill: incumbent; spsa: current estimate */
    gl_real x[GL_CLIMB_MAX];    /* the vector played this iteration */
    gl_real record;             /* hill: reward of the incumbent */
    gl_real r_plus;             /* spsa: reward of the + half */
    int8_t delta[GL_CLIMB_MAX]; /* spsa: +-1 */
    uint8_t has_record;
    uint8_t half;               /* spsa: 0 while playing +, 1 while playing - */
    int8_t kept;                /* last decision: 1 kept (spsa: R+ > R-), 0 not, -1 none yet */
    uint32_t n_rewards;
    gl_rng rng;
} gl_climb;

int  gl_climb_config_check(const gl_climb_config *cfg, const char **field);
bool gl_climb_config_equal(const gl_climb_config *a, const gl_climb_config *b);
/* Checks a learner's state (e.g. restored from a saved copy); 0, or -1
 * with the fault in *what. */
int  gl_climb_state_check(const gl_climb *c, const gl_climb_config *cfg, const char **what);
/* x0: the start vector in [0, 1]^n. */
void gl_climb_init(gl_climb *c, const gl_climb_config *cfg, const gl_real *x0,
                   uint32_t seed, uint32_t stream);
void gl_climb_reward(gl_climb *c, const gl_climb_config *cfg, gl_real reward);
static inline const gl_real *gl_climb_params(const gl_climb *c) { return c->x; }

#endif
