/* cs_bus: the modules' links and the reward radio, carried over LCM.
 *
 * Everything that crosses between modules, and everything worth keeping of
 * a run, is an LCM message on an in-process memq:// instance: neighbour
 * messages (NEIGHBOUR), the reward broadcast (REWARD), what reached each
 * controller (INPUT, JOINTS), what they commanded (COMMANDS), learner states (LEARNER), module poses
 * (POSES), run events (EVENT) and, first, the run's make-up (RUN_INFO).  One raw subscriber writes every message to the run's event log
 * with the simulated time as timestamp, so identical runs give identical
 * logs.  Neighbour messages and rewards reach the modules only through
 * their subscribers, after the link-fault model has spoken: a message is
 * routed to the module attached at the sender's connector at sending time,
 * may be lost, delayed by whole communication steps, and is serialised on
 * its link at the link's baud rate. */
#ifndef CS_BUS_H
#define CS_BUS_H

#include <stdbool.h>
#include <stdint.h>

#include "common/sh_err.h"
#include "gaitlearn_geometry_t.h"
#include "gaitlearn_run_info_t.h"

#define CS_MAX_CONNECTORS 8

typedef struct {
    double loss;        /* probability that a neighbour message is lost */
    int delay_steps;    /* whole communication steps a message is late */
    double baud;        /* link rate in bit/s, 10 bits a byte; 0 = unlimited */
    double reward_loss; /* probability that a module misses a broadcast */
} cs_links;

typedef struct cs_bus cs_bus;

/* log_path may be NULL (no log).  The log is written to log_path.part and
 * renamed to log_path by cs_bus_finish, so an interrupted run never leaves
 * a file that looks complete. */
cs_bus *cs_bus_create(int n_modules, const cs_links *links, uint64_t seed,
                      const char *log_path, sh_err *err);
typedef enum {
    CS_LOG_KEEP,    /* complete: renamed into place */
    CS_LOG_PARTIAL, /* interrupted or failed: flushed and left as log_path.part */
    CS_LOG_DISCARD  /* never started: removed */
} cs_log_fate;

/* The log being written (log_path.part), or NULL; and a flush of it for
 * the watchdog (cs_watchdog.h), which ends a run from another thread. */
const char *cs_bus_log_part(const cs_bus *b);
void cs_bus_flush_log(void *bus);

/* Closes the log as `fate` says and frees b. */
int cs_bus_finish(cs_bus *b, cs_log_fate fate, sh_err *err);
void cs_bus_set_links(cs_bus *b, const cs_links *links);
/* While withheld, a module misses every reward broadcast (logged as not
 * received): it does not learn.  A reconfiguration withholds the rewards of
 * the modules carrying it out. */
void cs_bus_withhold_reward(cs_bus *b, int module, bool withhold);

/* Publishing.  Times are simulated microseconds. */
void cs_bus_send(cs_bus *b, int64_t now, int64_t step, int sender, int con, int receiver,
                 int receiver_con, int32_t payload);
void cs_bus_reward(cs_bus *b, int64_t now, int32_t iteration, double reward, double window,
                   const double com[3]);
void cs_bus_event(cs_bus *b, int64_t now, int kind, int module, const char *detail);
void cs_bus_learner(cs_bus *b, int64_t now, int module, int32_t iteration, int n_choices,
                    const int16_t *choices, int n_q, const double *q);
void cs_bus_joints(cs_bus *b, int64_t now, int n, const float *angles);
/* n actuator commands (mode, value), module after module. */
void cs_bus_commands(cs_bus *b, int64_t now, int n, const int32_t *mode, const double *command);
void cs_bus_input(cs_bus *b, int64_t now, int module, bool has_reward, int32_t reward_iteration,
                  double reward, const int32_t *msg_in);
/* The first message of a log: what the run is made of. */
void cs_bus_run_info(cs_bus *b, const gaitlearn_run_info_t *info);
/* The second: what the robot looks like. */
void cs_bus_geometry(cs_bus *b, const gaitlearn_geometry_t *geometry);
/* Poses: n modules, each with n_parts parts (position, quaternion w x y z)
 * and n_joints joint angles, packed module after module. */
void cs_bus_poses(cs_bus *b, int64_t now, const double com[3], int n, const int8_t *n_parts,
                  const double (*pos)[3], const double (*quat)[4], const int8_t *n_joints,
                  const double *joints);

/* Runs every handler for what was published, then moves the messages due
 * by `now` into the modules' inboxes.  Call once per communication step. */
int cs_bus_deliver(cs_bus *b, int64_t now, sh_err *err);
/* The message waiting at a module's connector (0 if none); taking it
 * empties the slot. */
int32_t cs_bus_take_message(cs_bus *b, int module, int con);
/* 1 and the reward if one reached the module since the last call. */
int cs_bus_take_reward(cs_bus *b, int module, int32_t *iteration, double *reward);

#endif
