#include "gl_iteration.h"

void gl_iteration_init(gl_iteration *it, gl_real start_time)
{
    *it = (gl_iteration){.iteration = 0, .last_reward = -1, .start = start_time};
}

static void begin(gl_iteration *it, int32_t iteration, gl_real start)
{
    it->iteration = iteration;
    it->start = start;
    it->announce = 1;
}

static int32_t highest_sync(const int32_t *msg_in, unsigned n)
{
    int32_t best = -1;
    for (unsigned c = 0; c < n; c++)
        if (GL_MSG_TYPE(msg_in[c]) == GL_MSG_SYNC && GL_MSG_PAYLOAD(msg_in[c]) > best)
            best = GL_MSG_PAYLOAD(msg_in[c]);
    return best;
}

gl_boundary gl_iteration_tick(gl_iteration *it, const gl_iteration_config *cfg,
                              gl_real now, int32_t reward_iteration,
                              const int32_t *msg_in, unsigned n_connectors)
{
    it->announce = 0;
    if (reward_iteration > it->last_reward) {
        it->last_reward = reward_iteration;
        if (reward_iteration >= it->iteration) {
            begin(it, reward_iteration + 1, now);
            return GL_BOUNDARY_REWARD;
        }
    }
    int32_t sync = highest_sync(msg_in, n_connectors);
    if (sync > it->iteration) {
        begin(it, sync, now);
        return GL_BOUNDARY_NO_REWARD;
    }
    if (now - it->start >= cfg->period * (1 + cfg->timeout)) {
        begin(it, it->iteration + 1, it->start + cfg->period);
        return GL_BOUNDARY_NO_REWARD;
    }
    return GL_BOUNDARY_NONE;
}

gl_real gl_iteration_phase(const gl_iteration *it, const gl_iteration_config *cfg,
                           gl_real now)
{
    gl_real p = (now - it->start) / cfg->period;
    return p < 0 ? 0 : (p > 1 ? 1 : p);
}

int32_t gl_iteration_message(const gl_iteration *it)
{
    return it->announce ? GL_MSG(GL_MSG_SYNC, it->iteration) : 0;
}
