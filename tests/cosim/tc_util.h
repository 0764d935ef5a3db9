/* tc_util: what the cosim tests share: a bus (cs_bus.h) whose log goes to a
 * file of this process in /tmp, and the EVENT messages read back from it. */
#ifndef TC_UTIL_H
#define TC_UTIL_H

#include "cosim/cs_bus.h"

extern cs_bus *tc_bus;

/* For a suite's .init and .fini: a bus for RB_MAX_MODULES modules, no link
 * faults, seed 1; closing it removes its log. */
void tc_bus_open(void);
void tc_bus_close(void);

typedef struct {
    int64_t utime;
    int kind, module;
    char detail[256];
} tc_event;

/* Closes tc_bus keeping its log, reads the log's EVENT messages into ev (at
 * most max) and removes the log; returns how many there were. */
int tc_bus_events(tc_event *ev, int max);

#endif
