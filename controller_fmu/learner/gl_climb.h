/* Distributed parameter learning from the one shared reward: hill climbing
 * with an evaluated incumbent, and SPSA with Spall's gain sequences.
 *
 * Each module runs one gl_climb over its own parameters only, normalised
 * to [0, 1] (circular parameters such as a phase wrap around instead of
 * being clipped).  There is no central optimiser: every module perturbs
 * its own vector with its own generator and decides from the reward that
 * all modules receive (all modules that heard the same rewards take the
 * same accept/reject decisions).  Event driven like gl_learner: before each
 * iteration the caller asks gl_climb_next() what to play, saying whether
 * the iteration is an evaluation (the incumbent is played: the greedy
 * gait), plays gl_climb_params(), and reports the iteration's reward with
 * gl_climb_reward().  An iteration without a reward is not reported: a
 * candidate (or SPSA half) that missed its reward is played again.
 *
 * Hill climbing (GL_CLIMB_HILL), (1+1) with an evaluated incumbent:
 *   the incumbent's reward estimate `record` comes from its own
 *   measurements only: the mean of its evaluations (the last GL_CLIMB_MEAS
 *   weighted as a running mean), so a lucky sample is re-measured away and
 *   rejected rewards never move it.  A candidate is incumbent + U(-s, s)
 *   per parameter; its reward R > record replaces the incumbent (record :=
 *   R, one measurement); otherwise the candidate is dropped.  The step s
 *   follows the 1/5 success rule: s *= e^adapt on a success, e^(-adapt/4)
 *   on a failure (steady at 1 success in 5), within [sigma/8, 4 sigma]
 *   and at most 0.5.
 *
 * SPSA (GL_CLIMB_SPSA), Spall (1998), maximising:
 *   estimate k draws delta in {-1, +1}^n, plays theta + c_k delta, then
 *   theta - c_k delta, and estimates g = (R+ - R-) / (2 c_k) delta, with
 *   c_k = sigma / (k + 1)^0.101.  As Spall recommends, the gain comes from
 *   the first `calibrate` estimates at theta_0 (no step is taken meanwhile):
 *   a = step (A + 1)^0.602 / mean |g|, so that the first steps move each
 *   parameter by about `step`; step j (estimate calibrate + j) is then
 *   theta += a_j g with a_j = a / (j + 1 + A)^0.602 (A = `stability`).  A step is clipped to
 *   +-2 step per parameter (one wild estimate cannot throw the gait away).
 *   Evaluations measure theta (record, as for hill climbing) and do not
 *   enter the gradient. */
#ifndef GL_CLIMB_H
#define GL_CLIMB_H

#include "gl_config.h"
#include "gl_rng.h"

#define GL_CLIMB_MAX 12 /* parameters of one module (3 per actuator) */
#define GL_CLIMB_MEAS 4 /* evaluations of the incumbent averaged at most */

typedef enum { GL_CLIMB_HILL = 0, GL_CLIMB_SPSA = 1, GL_CLIMB_COUNT } gl_climb_method;

/* What the current vector is. */
typedef enum {
    GL_PLAY_INCUMBENT = 0, /* an evaluation: the incumbent (hill) or theta (spsa) */
    GL_PLAY_CANDIDATE = 1, /* hill: a perturbed incumbent */
    GL_PLAY_PLUS = 2,      /* spsa: theta + c_k delta */
    GL_PLAY_MINUS = 3      /* spsa: theta - c_k delta */
} gl_climb_play;

typedef struct {
    gl_climb_method method;
    uint8_t n;           /* parameters, 1..GL_CLIMB_MAX */
    uint16_t wrap_mask;  /* bit i set: parameter i is circular */
    gl_real sigma;       /* hill: first step; spsa: c, the first perturbation; (0, 0.5] */
    gl_real adapt;       /* hill: 1/5-rule rate, [0, 1] (0: constant step) */
    gl_real step;        /* spsa: wanted size of the first steps, (0, 0.5] */
    gl_real stability;   /* spsa: A, >= 0 */
    uint8_t calibrate;   /* spsa: estimates that choose a, >= 1 */
} gl_climb_config;

typedef struct {
    gl_real best[GL_CLIMB_MAX]; /* hill: incumbent; spsa: theta */
    gl_real cand[GL_CLIMB_MAX]; /* hill: the pending candidate */
    gl_real x[GL_CLIMB_MAX];    /* the vector played this iteration */
    gl_real record;             /* reward estimate of the incumbent (theta) */
    gl_real s;                  /* hill: current step */
    gl_real r_plus;             /* spsa: reward of the + half */
    gl_real a;                  /* spsa: gain numerator, 0 until calibrated */
    gl_real g_sum;              /* spsa: sum of |g| over the calibration */
    int8_t delta[GL_CLIMB_MAX]; /* spsa: +-1 */
    uint8_t play;               /* gl_climb_play */
    uint8_t pending;            /* a candidate (hill) or pair (spsa) awaits its rewards */
    uint8_t has_plus;           /* spsa: r_plus is measured */
    uint8_t n_meas;             /* evaluations in record, 0..GL_CLIMB_MEAS */
    int8_t kept;                /* last decision: 1 kept (spsa: R+ > R-), 0 not, -1 none yet */
    uint32_t k;                 /* spsa: gradient estimates made */
    uint32_t accepted, judged;  /* hill: candidates kept / judged */
    uint32_t n_rewards;
    gl_rng rng;
} gl_climb;

int  gl_climb_config_check(const gl_climb_config *cfg, const char **field);
bool gl_climb_config_equal(const gl_climb_config *a, const gl_climb_config *b);
/* Checks a learner's state (e.g. restored from a saved copy); 0, or -1
 * with the fault in *what. */
int  gl_climb_state_check(const gl_climb *c, const gl_climb_config *cfg, const char **what);
/* x0: the start vector in [0, 1]^n; the first iteration evaluates it. */
void gl_climb_init(gl_climb *c, const gl_climb_config *cfg, const gl_real *x0,
                   uint32_t seed, uint32_t stream);
/* The reward of the vector played (gl_climb_params). */
void gl_climb_reward(gl_climb *c, const gl_climb_config *cfg, gl_real reward);
/* Choose the next iteration's vector: the incumbent if `evaluate` (or if it
 * was never measured), else the pending or a new exploring vector. */
void gl_climb_next(gl_climb *c, const gl_climb_config *cfg, bool evaluate);
static inline const gl_real *gl_climb_params(const gl_climb *c) { return c->x; }
/* spsa: the perturbation c_k of estimate k, and the gain a_j of step j (the
 * estimate calibrate + j; 0 before a is chosen). */
gl_real gl_spsa_c(const gl_climb_config *cfg, uint32_t k);
gl_real gl_spsa_a(const gl_climb *c, const gl_climb_config *cfg, uint32_t j);
/* x^p for x >= 1 without libm (relative error < 1e-12). */
gl_real gl_pow(gl_real x, gl_real p);

#endif
