#include "gl_iteration.h"

void gl_iteration_init(gl_iteration *it, gl_real start_time)
{
    *it = (gl_iteration){.iteration = 0, .rewards = 0, .start = start_time};
}

bool gl_iteration_config_equal(const gl_iteration_config *a, const gl_iteration_config *b)
{
    return a->period == b->period && a->timeout == b->timeout;
}

int gl_iteration_state_check(const gl_iteration *it, const char **what)
{
    if (it->iteration < 0)
        *what = "clock: negative iteration";
    else if (it->rewards < 0)
        *what = "clock: negative reward count";
    else if (!gl_finite(it->start))
        *what = "clock: iteration start is not a finite time";
    else if (it->announce > 1)
        *what = "clock: announce flag is not 0 or 1";
    else
        return 0;
    return -1;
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

/* Each lost boundary is placed where it should have been (start += T),
 * so several can pass within one long step: boundary j (from 0) has passed
 * by `end` when end - (start + j T) >= T (1 + timeout).  Counted, not
 * looped, so the work per step is bounded whatever the times. */
static bool timeouts(gl_iteration *it, const gl_iteration_config *cfg, gl_real end)
{
    gl_real late = end - it->start - cfg->period * (1 + cfg->timeout);
    if (!(late >= 0))
        return false;
    gl_real beyond = late / cfg->period;
    int32_t room = INT32_MAX - it->iteration;
    int32_t n = beyond >= (gl_real)room - 1 ? room : (int32_t)beyond + 1;
    if (n <= 0)
        return false;
    begin(it, it->iteration + n, it->start + (gl_real)n * cfg->period);
    return true;
}

gl_boundary gl_iteration_tick(gl_iteration *it, const gl_iteration_config *cfg,
                              gl_real now, gl_real end, int32_t reward_count,
                              const int32_t *msg_in, unsigned n_connectors)
{
    it->announce = 0;
    gl_boundary b = GL_BOUNDARY_NONE;
    int32_t sync = highest_sync(msg_in, n_connectors);
    if (reward_count > it->rewards) {
        it->rewards = reward_count;
        /* count k + 1 ends iteration k: one the module is in, or beyond */
        if (reward_count > it->iteration) {
            begin(it, reward_count, now);
            b = GL_BOUNDARY_REWARD;
        }
    }
    if (b == GL_BOUNDARY_NONE && sync > it->iteration) {
        begin(it, sync, now);
        b = GL_BOUNDARY_NO_REWARD;
    }
    if (timeouts(it, cfg, end) && b == GL_BOUNDARY_NONE)
        b = GL_BOUNDARY_NO_REWARD;
    return b;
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
