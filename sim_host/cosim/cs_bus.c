/* cs_bus: LCM memq bus, link-fault model and the deterministic run log. */
#include "cosim/cs_bus.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/sh_rng.h"
#include "cosim/cs_log.h"
#include "gaitlearn_commands_t.h"
#include "gaitlearn_event_t.h"
#include "gaitlearn_joints_t.h"
#include "gaitlearn_learner_state_t.h"
#include "gaitlearn_log_check_t.h"
#include "gaitlearn_module_input_t.h"
#include "gaitlearn_neighbour_msg_t.h"
#include "gaitlearn_poses_t.h"
#include "gaitlearn_reward_t.h"
#include "gaitlearn_run_info_t.h"

#define BUF_BYTES (1 << 20)
#define MSG_BYTES 6 /* a message word plus framing on the IR link */

typedef struct {
    int64_t due;
    int receiver, con;
    int32_t payload;
} pending;

typedef struct {
    int has;
    int32_t iteration;
    double reward;
} reward_slot;

struct cs_bus {
    lcm_t *lc;
    lcm_eventlog_t *log;
    char log_path[4096], part_path[4096 + 8]; /* cs_run bounds the folder (CS_PATH_MAX) */
    int64_t now;
    int n;
    cs_links links;
    sh_rng rng;
    int64_t *busy_until; /* per (module, connector) link */
    int32_t *inbox;      /* per (module, connector) */
    reward_slot *rewards;
    pending *queue;
    int n_queue, cap_queue;
    int8_t *received;    /* scratch for a broadcast */
    bool *withheld;      /* modules that get no reward now */
    uint8_t *buf;
    int failed;          /* a handler could not decode or log */
    /* the CRCs of the events logged since the last CHECKSUM (cs_log.h) */
    int n_crc;
    int64_t crc_first;
    int32_t crc[CS_LOG_CHECK_EVERY];
};

/* ---- the log ----------------------------------------------------------- */

static void write_check(cs_bus *b, bool last);

/* An event into the log, its CRC into the block: the block is closed by a
 * CHECKSUM after RUN_INFO and after every CS_LOG_CHECK_EVERY events. */
static void log_event(cs_bus *b, const char *channel, const void *data, int32_t len)
{
    lcm_eventlog_event_t ev = {
        .eventnum = b->log->eventcount,
        .timestamp = b->now,
        .channellen = (int32_t)strlen(channel),
        .datalen = len,
        .channel = (char *)channel,
        .data = (void *)data,
    };
    if (lcm_eventlog_write_event(b->log, &ev) != 0)
        b->failed = 1;
    if (b->n_crc == 0)
        b->crc_first = ev.eventnum;
    b->crc[b->n_crc++] = (int32_t)cs_log_event_crc(channel, data, len);
    if (ev.eventnum == 0 || b->n_crc == CS_LOG_CHECK_EVERY)
        write_check(b, false);
}

static void write_check(cs_bus *b, bool last)
{
    uint8_t buf[64 + 4 * CS_LOG_CHECK_EVERY];
    gaitlearn_log_check_t m = {
        .sim_utime = b->now, .format = CS_LOG_FORMAT, .first_event = b->crc_first,
        .last = last, .n_events = b->n_crc, .crc32 = b->crc,
    };
    int n = gaitlearn_log_check_t_encode(buf, 0, (int)sizeof buf, &m);
    b->n_crc = 0;
    if (n < 0)
        b->failed = 1;
    else
        log_event(b, "CHECKSUM", buf, n);
}

/* ---- subscribers ------------------------------------------------------- */

static void on_any(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    cs_bus *b = user;
    if (b->log)
        log_event(b, channel, rb->data, (int32_t)rb->data_size);
}

static void on_neighbour(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    (void)channel;
    cs_bus *b = user;
    gaitlearn_neighbour_msg_t m;
    if (gaitlearn_neighbour_msg_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        b->failed = 1;
        return;
    }
    if (m.delivered && b->n_queue < b->cap_queue)
        b->queue[b->n_queue++] = (pending){m.deliver_utime, m.receiver_module,
                                           m.receiver_connector, m.payload};
}

static void on_reward(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    (void)channel;
    cs_bus *b = user;
    gaitlearn_reward_t m;
    if (gaitlearn_reward_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        b->failed = 1;
        return;
    }
    for (int i = 0; i < m.n_modules && i < b->n; i++)
        if (m.received[i])
            b->rewards[i] = (reward_slot){1, m.iteration, m.reward};
    gaitlearn_reward_t_decode_cleanup(&m);
}

/* ---- life cycle -------------------------------------------------------- */

cs_bus *cs_bus_create(int n_modules, const cs_links *links, uint64_t seed,
                      const char *log_path, sh_err *err)
{
    cs_bus *b = calloc(1, sizeof *b);
    int links_n = n_modules * CS_MAX_CONNECTORS;
    if (b) {
        b->n = n_modules;
        b->links = *links;
        b->cap_queue = links_n * 32;
        b->busy_until = calloc((size_t)links_n, sizeof *b->busy_until);
        b->inbox = calloc((size_t)links_n, sizeof *b->inbox);
        b->rewards = calloc((size_t)n_modules, sizeof *b->rewards);
        b->queue = calloc((size_t)b->cap_queue, sizeof *b->queue);
        b->received = calloc((size_t)n_modules, 1);
        b->withheld = calloc((size_t)n_modules, sizeof *b->withheld);
        b->buf = malloc(BUF_BYTES);
    }
    if (!b || !b->busy_until || !b->inbox || !b->rewards || !b->queue || !b->received ||
        !b->withheld || !b->buf) {
        cs_bus_finish(b, CS_LOG_DISCARD, NULL);
        sh_err_set(err, "sim_host", 0, "out of memory for the bus of %d modules", n_modules);
        return NULL;
    }
    sh_rng_seed(&b->rng, seed ^ 0x6c696e6b73ULL); /* "links": its own stream */
    /* memq:// never leaves the process; nothing here touches a network. */
    b->lc = lcm_create("memq://");
    if (!b->lc) {
        cs_bus_finish(b, CS_LOG_DISCARD, NULL);
        sh_err_set(err, "sim_host", 0, "cannot create the LCM memq:// bus");
        return NULL;
    }
    if (log_path && strlen(log_path) >= sizeof b->log_path) {
        cs_bus_finish(b, CS_LOG_DISCARD, NULL);
        sh_err_set(err, log_path, 0, "the log's path is too long (fix: give a shorter --out)");
        return NULL;
    }
    if (log_path) {
        snprintf(b->log_path, sizeof b->log_path, "%s", log_path);
        snprintf(b->part_path, sizeof b->part_path, "%s.part", log_path);
        b->log = lcm_eventlog_create(b->part_path, "w");
        if (!b->log) {
            cs_bus_finish(b, CS_LOG_DISCARD, NULL);
            sh_err_set(err, log_path, 0, "cannot write the run log (fix: check the folder exists "
                       "and is writable)");
            return NULL;
        }
    }
    lcm_subscribe(b->lc, ".*", on_any, b);
    lcm_subscribe(b->lc, "NEIGHBOUR", on_neighbour, b);
    lcm_subscribe(b->lc, "REWARD", on_reward, b);
    return b;
}

const char *cs_bus_log_part(const cs_bus *b)
{
    return b->log ? b->part_path : NULL;
}

void cs_bus_flush_log(void *bus)
{
    cs_bus *b = bus;
    if (b->log)
        fflush(b->log->f);
}

int cs_bus_finish(cs_bus *b, cs_log_fate fate, sh_err *err)
{
    int rc = 0;
    if (!b)
        return 0;
    if (b->log) {
        /* A log the run closes ends with its last CHECKSUM; one cut short
         * (a crash, a full disk) lacks it. */
        if (fate != CS_LOG_DISCARD && !b->failed)
            write_check(b, true);
        /* The FILE* is public in eventlog.h: flush and check before closing. */
        bool ok = fflush(b->log->f) == 0 && !ferror(b->log->f) && !b->failed;
        lcm_eventlog_destroy(b->log);
        if (fate != CS_LOG_DISCARD && !ok) {
            rc = sh_err_set(err, b->log_path, 0, "the run log could not be written completely "
                            "(disk full?); the events written so far are in %s", b->part_path);
            fate = CS_LOG_PARTIAL;
        }
        if (fate == CS_LOG_KEEP && rename(b->part_path, b->log_path) != 0)
            rc = sh_err_set(err, b->log_path, 0, "cannot move the finished log into place; it is "
                            "%s", b->part_path);
        if (fate == CS_LOG_DISCARD)
            unlink(b->part_path);
    }
    if (b->lc)
        lcm_destroy(b->lc);
    free(b->busy_until);
    free(b->inbox);
    free(b->rewards);
    free(b->queue);
    free(b->received);
    free(b->withheld);
    free(b->buf);
    free(b);
    return rc;
}

void cs_bus_set_links(cs_bus *b, const cs_links *links)
{
    b->links = *links;
}

/* ---- publishing -------------------------------------------------------- */

static double uniform(cs_bus *b)
{
    return (double)(sh_rng_next(&b->rng) >> 11) * (1.0 / 9007199254740992.0);
}

#define PUBLISH(b, channel, type, msg)                                             \
    do {                                                                           \
        int n_ = type##_encode((b)->buf, 0, BUF_BYTES, (msg));                     \
        if (n_ < 0 || lcm_publish((b)->lc, (channel), (b)->buf, (unsigned)n_) < 0) \
            (b)->failed = 1;                                                       \
    } while (0)

void cs_bus_send(cs_bus *b, int64_t now, int64_t step, int sender, int con, int receiver,
                 int receiver_con, int32_t payload)
{
    b->now = now;
    int64_t *busy = &b->busy_until[sender * CS_MAX_CONNECTORS + con];
    int64_t start = *busy > now ? *busy : now;
    int64_t tx = b->links.baud > 0 ? (int64_t)(MSG_BYTES * 10 * 1e6 / b->links.baud + 0.5) : 0;
    *busy = start + tx;
    bool lost = receiver < 0 || (b->links.loss > 0 && uniform(b) < b->links.loss);
    gaitlearn_neighbour_msg_t m = {
        .sim_utime = now,
        .deliver_utime = start + tx + (int64_t)b->links.delay_steps * step,
        .sender_module = sender,
        .sender_connector = (int8_t)con,
        .receiver_module = receiver,
        .receiver_connector = (int8_t)receiver_con,
        .payload = payload,
        .delivered = !lost,
    };
    PUBLISH(b, "NEIGHBOUR", gaitlearn_neighbour_msg_t, &m);
}

void cs_bus_reward(cs_bus *b, int64_t now, int32_t iteration, double reward, double window,
                   const double com[3])
{
    b->now = now;
    for (int i = 0; i < b->n; i++)
        b->received[i] = !(b->links.reward_loss > 0 && uniform(b) < b->links.reward_loss) &&
                         !b->withheld[i];
    gaitlearn_reward_t m = {
        .sim_utime = now, .iteration = iteration, .reward = reward, .window_s = window,
        .com = {com[0], com[1], com[2]}, .n_modules = b->n, .received = b->received,
    };
    PUBLISH(b, "REWARD", gaitlearn_reward_t, &m);
}

void cs_bus_withhold_reward(cs_bus *b, int module, bool withhold)
{
    b->withheld[module] = withhold;
}

void cs_bus_event(cs_bus *b, int64_t now, int kind, int module, const char *detail)
{
    b->now = now;
    gaitlearn_event_t m = {.sim_utime = now, .kind = (int8_t)kind, .module = module,
                           .detail = (char *)detail};
    PUBLISH(b, "EVENT", gaitlearn_event_t, &m);
}

void cs_bus_learner(cs_bus *b, int64_t now, int module, int32_t iteration, int n_choices,
                    const int16_t *choices, int n_q, const double *q)
{
    b->now = now;
    gaitlearn_learner_state_t m = {
        .sim_utime = now, .module = module, .iteration = iteration,
        .n_choices = (int16_t)n_choices, .choice = (int16_t *)choices,
        .n_q = (int16_t)n_q, .q = (double *)q,
    };
    PUBLISH(b, "LEARNER", gaitlearn_learner_state_t, &m);
}

void cs_bus_joints(cs_bus *b, int64_t now, int n, const float *angles)
{
    b->now = now;
    gaitlearn_joints_t m = {.sim_utime = now, .n_modules = n, .angle = (float *)angles};
    PUBLISH(b, "JOINTS", gaitlearn_joints_t, &m);
}

void cs_bus_commands(cs_bus *b, int64_t now, int n, const int32_t *mode, const double *command)
{
    b->now = now;
    gaitlearn_commands_t m = {.sim_utime = now, .n_values = n, .mode = (int32_t *)mode,
                              .command = (double *)command};
    PUBLISH(b, "COMMANDS", gaitlearn_commands_t, &m);
}

void cs_bus_poses(cs_bus *b, int64_t now, const double com[3], int n, const int8_t *n_parts,
                  const double (*pos)[3], const double (*quat)[4], const int8_t *n_joints,
                  const double *joints)
{
    enum { MAX_MODULES = 512, MAX_PARTS = 4 };
    b->now = now;
    gaitlearn_module_pose_t mods[MAX_MODULES];
    double *rows_p[MAX_MODULES * MAX_PARTS], *rows_q[MAX_MODULES * MAX_PARTS];
    int part = 0, joint = 0;
    n = n < MAX_MODULES ? n : MAX_MODULES;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < n_parts[i]; k++) {
            rows_p[part + k] = (double *)pos[part + k];
            rows_q[part + k] = (double *)quat[part + k];
        }
        mods[i] = (gaitlearn_module_pose_t){
            .module = i, .n_parts = n_parts[i], .position = &rows_p[part],
            .quaternion = &rows_q[part], .n_joints = n_joints[i], .joint = (double *)&joints[joint],
        };
        part += n_parts[i];
        joint += n_joints[i];
    }
    gaitlearn_poses_t m = {.sim_utime = now, .com = {com[0], com[1], com[2]}, .n_modules = n,
                           .modules = mods};
    PUBLISH(b, "POSES", gaitlearn_poses_t, &m);
}

void cs_bus_input(cs_bus *b, int64_t now, int module, bool has_reward, int32_t reward_iteration,
                  double reward, const int32_t *msg_in)
{
    b->now = now;
    gaitlearn_module_input_t m = {.sim_utime = now, .module = module, .has_reward = has_reward,
                                  .reward_iteration = reward_iteration, .reward = reward};
    memcpy(m.msg_in, msg_in, sizeof m.msg_in);
    PUBLISH(b, "INPUT", gaitlearn_module_input_t, &m);
}

/* Once per run, a message of any size (the recorded texts may exceed the
 * scratch buffer). */
#define PUBLISH_ONCE(b, channel, type, msg)                                        \
    do {                                                                           \
        int n_ = type##_encoded_size(msg);                                         \
        uint8_t *buf_ = n_ > 0 ? malloc((size_t)n_) : NULL;                        \
        if (!buf_ || type##_encode(buf_, 0, n_, (msg)) < 0 ||                      \
            lcm_publish((b)->lc, (channel), buf_, (unsigned)n_) < 0)               \
            (b)->failed = 1;                                                       \
        free(buf_);                                                                \
    } while (0)

void cs_bus_run_info(cs_bus *b, const gaitlearn_run_info_t *info)
{
    b->now = 0;
    PUBLISH_ONCE(b, "RUN_INFO", gaitlearn_run_info_t, info);
}

void cs_bus_geometry(cs_bus *b, const gaitlearn_geometry_t *geometry)
{
    b->now = 0;
    PUBLISH_ONCE(b, "GEOMETRY", gaitlearn_geometry_t, geometry);
}

/* ---- delivery ---------------------------------------------------------- */

int cs_bus_deliver(cs_bus *b, int64_t now, sh_err *err)
{
    int rc;
    /* lcm_handle_timeout waits in select(), which a signal (SIGINT/SIGTERM,
     * which end the run cleanly) interrupts whatever SA_RESTART says: that
     * is no bus failure, so look again. */
    do {
        errno = 0;
        rc = lcm_handle_timeout(b->lc, 0);
    } while (rc > 0 || (rc < 0 && errno == EINTR));
    if ((rc < 0 || b->failed) && !b->log_path[0])
        return sh_err_set(err, "sim_host", 0, "the LCM bus failed to carry a message");
    if (rc < 0 || b->failed)
        return sh_err_set(err, b->log_path, 0, "the LCM bus failed to carry or log a message (disk "
                          "full?); the run stops, and the events logged so far are in %s",
                          b->part_path);
    /* A connector holds one word per step; later ones wait their turn. */
    int kept = 0;
    for (int i = 0; i < b->n_queue; i++) {
        pending p = b->queue[i];
        int32_t *slot = &b->inbox[p.receiver * CS_MAX_CONNECTORS + p.con];
        if (p.due <= now && *slot == 0)
            *slot = p.payload;
        else
            b->queue[kept++] = p;
    }
    b->n_queue = kept;
    return 0;
}

int32_t cs_bus_take_message(cs_bus *b, int module, int con)
{
    int32_t *slot = &b->inbox[module * CS_MAX_CONNECTORS + con];
    int32_t m = *slot;
    *slot = 0;
    return m;
}

int cs_bus_take_reward(cs_bus *b, int module, int32_t *iteration, double *reward)
{
    reward_slot *s = &b->rewards[module];
    if (!s->has)
        return 0;
    *iteration = s->iteration;
    *reward = s->reward;
    s->has = 0;
    return 1;
}
