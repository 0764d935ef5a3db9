/* tc_util: the cosim tests' bus and its log's events. */
#include "tc_util.h"

#include <criterion/criterion.h>
#include <lcm/eventlog.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "gaitlearn_event_t.h"
#include "robot/rb_model.h"

cs_bus *tc_bus;
static char log_path[64];

void tc_bus_open(void)
{
    snprintf(log_path, sizeof log_path, "/tmp/cs-test-%d.lcmlog", (int)getpid());
    cs_links links = {0};
    sh_err err;
    tc_bus = cs_bus_create(RB_MAX_MODULES, &links, 1, log_path, &err);
    cr_assert_not_null(tc_bus, "%s", err.msg);
}

void tc_bus_close(void)
{
    cs_bus_finish(tc_bus, CS_LOG_DISCARD, NULL);
    tc_bus = NULL;
}

int tc_bus_events(tc_event *ev, int max)
{
    sh_err err = {0};
    /* the log's subscriber writes what was published when the bus delivers */
    cr_assert_eq(cs_bus_deliver(tc_bus, INT64_MAX, &err), 0, "%s", err.msg);
    cr_assert_eq(cs_bus_finish(tc_bus, CS_LOG_KEEP, &err), 0, "%s", err.msg);
    tc_bus = NULL;
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    cr_assert_not_null(log, "cannot read %s", log_path);
    int n = 0;
    for (lcm_eventlog_event_t *e; (e = lcm_eventlog_read_next_event(log));
         lcm_eventlog_free_event(e)) {
        gaitlearn_event_t m;
        if (strcmp(e->channel, "EVENT") != 0)
            continue;
        cr_assert_geq(gaitlearn_event_t_decode(e->data, 0, e->datalen, &m), 0, "a bad EVENT");
        if (n < max) {
            ev[n] = (tc_event){.utime = m.sim_utime, .kind = m.kind, .module = m.module};
            snprintf(ev[n].detail, sizeof ev[n].detail, "%s", m.detail);
        }
        n++;
        gaitlearn_event_t_decode_cleanup(&m);
    }
    lcm_eventlog_destroy(log);
    unlink(log_path);
    return n;
}
