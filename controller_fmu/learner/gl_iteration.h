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
    int32_t last_reward;     /* highest reward number seen, -1 for none */
    gl_real start;           /* s, when the current iteration began */
    uint8_t announce;        /* 1 if SYNC(iteration) must go out this step */
} gl_iteration;

bool gl_iteration_config_equal(const gl_iteration_config *a, const gl_iteration_config *b);
/* Checks a clock's state (e.g. restored from a saved copy); 0, or -1 with
 * the fault in *what. */
int gl_iteration_state_check(const gl_iteration *it, const char **what);

void gl_iteration_init(gl_iteration *it, gl_real start_time);
/* Inspect inputs at the start of a step at time `now`.  After a reward or
 * SYNC boundary, every timeout boundary that has passed by `now` is taken
 * too, so a step longer than an iteration advances the count by as many
 * iterations as it covers (a step of 4.3 T with no reward or SYNC: 4). */
gl_boundary gl_iteration_tick(gl_iteration *it, const gl_iteration_config *cfg,
                              gl_real now, int32_t reward_iteration,
                              const int32_t *msg_in, unsigned n_connectors);
/* Elapsed fraction of the current iteration at `now`, clipped to [0, 1]. */
gl_real gl_iteration_phase(const gl_iteration *it, const gl_iteration_config *cfg,
                           gl_real now);
/* Message to put on every connector for this step (0 = none). */
int32_t gl_iteration_message(const gl_iteration *it);

#endif
