/* A module's learning-iteration clock, kept in step without a global clock.
 *
 * Iteration k of every module should cover the same T seconds.  The shared
 * reward broadcast marks the boundaries: the reward numbered k ends
 * iteration k.  When a module misses that broadcast it still learns the
 * boundary from its neighbours: every module that starts iteration j sends
 * SYNC(j) on all its connectors, and a module that receives SYNC(j) for a
 * j beyond its own iteration starts j at once (and relays it, since starting
 * an iteration sends SYNC).  A module that hears nothing at all starts the
 * next iteration on its own after T * (1 + timeout), placing it where the
 * boundary should have been so that its phase stays aligned.
 *
 * Rewards are counted from 1: the reward of iteration k is broadcast with
 * the count k + 1, and a count of 0 means "no reward yet", so an input a
 * master leaves at 0 (as an unconnected one is) never ends an iteration,
 * as a message word 0 is never a message.
 *
 * A boundary without a reward is reported as GL_BOUNDARY_NO_REWARD: the
 * learners must not update.  A reward for an iteration the module has
 * already left (it arrived late) is ignored. */
#ifndef GL_ITERATION_H
#define GL_ITERATION_H

#include "gl_config.h"

/* Message word on a connector (FMI Integer): 0 means "no message". */
#define GL_MSG_TYPE_SHIFT 24
#define GL_MSG_SYNC       1
#define GL_MSG_PAYLOAD_MASK 0x00ffffff
#define GL_MSG(type, payload) \
    ((int32_t)(((uint32_t)(type) << GL_MSG_TYPE_SHIFT) | ((uint32_t)(payload) & GL_MSG_PAYLOAD_MASK)))
#define GL_MSG_TYPE(msg)    ((int32_t)((uint32_t)(msg) >> GL_MSG_TYPE_SHIFT))
#define GL_MSG_PAYLOAD(msg) ((int32_t)((uint32_t)(msg) & GL_MSG_PAYLOAD_MASK))

typedef enum {
    GL_BOUNDARY_NONE = 0,
    GL_BOUNDARY_REWARD = 1,    /* reward for the iteration just ended */
    GL_BOUNDARY_NO_REWARD = 2  /* started by SYNC or by timeout */
} gl_boundary;

typedef struct {
    gl_real period;   /* T, s */
    gl_real timeout;  /* fraction of T to wait for a late reward */
} gl_iteration_config;

typedef struct {
    int32_t iteration;       /* current iteration number, from 0 */
    int32_t rewards;         /* highest reward count seen, 0 for none */
    gl_real start;           /* s, when the current iteration began */
    uint8_t announce;        /* 1 if SYNC(iteration) must go out this step */
} gl_iteration;

bool gl_iteration_config_equal(const gl_iteration_config *a, const gl_iteration_config *b);
/* Checks a clock's state (e.g. restored from a saved copy); 0, or -1 with
 * the fault in *what. */
int gl_iteration_state_check(const gl_iteration *it, const char **what);

void gl_iteration_init(gl_iteration *it, gl_real start_time);
/* One communication step from `now` to `end`: the inputs (the reward
 * count, the words on the connectors) are the values at `now`, and a reward
 * or SYNC boundary is taken at `now`; then every timeout boundary that
 * passes by `end` is taken too, so the state after the step is the one for
 * `end` whatever the step's length: a step longer than an iteration
 * advances the count by as many iterations as it covers (steps of 4.3 T
 * with no reward or SYNC: 4, 8, 12 after the first three), as fine steps
 * would.  Returns the first boundary taken. */
gl_boundary gl_iteration_tick(gl_iteration *it, const gl_iteration_config *cfg,
                              gl_real now, gl_real end, int32_t reward_count,
                              const int32_t *msg_in, unsigned n_connectors);
/* Elapsed fraction of the current iteration at `now`, clipped to [0, 1]. */
gl_real gl_iteration_phase(const gl_iteration *it, const gl_iteration_config *cfg,
                           gl_real now);
/* Message to put on every connector for this step (0 = none). */
int32_t gl_iteration_message(const gl_iteration *it);

#endif
