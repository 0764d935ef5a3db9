/* Fuzz target: reading a run log as sim_host does (cs_log's checks, then
 * lcm_eventlog) and decoding every message with the generated decoders of
 * its channel's type. */
#include <lcm/eventlog.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cosim/cs_log.h"
#include "fz_file.h"
#include "gaitlearn_commands_t.h"
#include "gaitlearn_event_t.h"
#include "gaitlearn_geometry_t.h"
#include "gaitlearn_joints_t.h"
#include "gaitlearn_learner_state_t.h"
#include "gaitlearn_log_check_t.h"
#include "gaitlearn_module_input_t.h"
#include "gaitlearn_neighbour_msg_t.h"
#include "gaitlearn_poses_t.h"
#include "gaitlearn_reward_t.h"
#include "gaitlearn_run_info_t.h"

#define DECODE(type, ev)                                                     \
    do {                                                                     \
        type m;                                                              \
        if (type##_decode((ev)->data, 0, (ev)->datalen, &m) >= 0)            \
            type##_decode_cleanup(&m);                                       \
    } while (0)

static void decode(const lcm_eventlog_event_t *ev)
{
    const char *c = ev->channel;
    if (strcmp(c, "RUN_INFO") == 0) DECODE(gaitlearn_run_info_t, ev);
    else if (strcmp(c, "EVENT") == 0) DECODE(gaitlearn_event_t, ev);
    else if (strcmp(c, "GEOMETRY") == 0) DECODE(gaitlearn_geometry_t, ev);
    else if (strcmp(c, "JOINTS") == 0) DECODE(gaitlearn_joints_t, ev);
    else if (strcmp(c, "COMMANDS") == 0) DECODE(gaitlearn_commands_t, ev);
    else if (strcmp(c, "LEARNER") == 0) DECODE(gaitlearn_learner_state_t, ev);
    else if (strcmp(c, "INPUT") == 0) DECODE(gaitlearn_module_input_t, ev);
    else if (strcmp(c, "NEIGHBOUR") == 0) DECODE(gaitlearn_neighbour_msg_t, ev);
    else if (strcmp(c, "POSES") == 0) DECODE(gaitlearn_poses_t, ev);
    else if (strcmp(c, "REWARD") == 0) DECODE(gaitlearn_reward_t, ev);
    else if (strcmp(c, "CHECKSUM") == 0) DECODE(gaitlearn_log_check_t, ev);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, ".lcmlog");
    sh_err err = {{0}};
    if (cs_log_check(path, &err) != 0) {
        if (!err.msg[0])
            abort();
        return 0;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log)
        abort(); /* cs_log_check read it */
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        if (cs_log_message_ok(path, ev->eventnum, ev->channel, ev->data, ev->datalen, &err) == 0)
            decode(ev);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return 0;
}
