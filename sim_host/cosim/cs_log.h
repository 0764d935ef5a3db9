/* cs_log: checks that make an LCM run log safe to read.
 *
 * A log is untrusted input (it may come from anyone, or be cut short by a
 * crash or a full disk).  LCM's reader resynchronises on the next magic
 * number after garbage, silently skipping events, and allocates whatever
 * length a header claims; the generated C decoders trust the array counts
 * in a message (a huge count overflows their size arithmetic).  So before
 * a log is read with lcm_eventlog and decoded:
 *   - cs_log_check walks every event header: the LCM magic where an event
 *     must start, event numbers 0, 1, 2, ..., a channel name of 1 to
 *     CS_LOG_MAX_CHANNEL printable characters, a data length of at most
 *     CS_LOG_MAX_DATA that ends inside the file, timestamps that never go
 *     back; the log must end exactly after its last event;
 *   - cs_log_message_ok checks, before a message is decoded, that its bytes
 *     have exactly the layout of its channel's type: every string ends in
 *     its NUL, every array count is in [0, CS_LOG_MAX_COUNT] and fits the
 *     bytes there are.  The generated decoders then cannot fail half-way
 *     (which leaks what they allocated) nor read past a string.
 * Each error names the byte or event and what is wrong. */
#ifndef CS_LOG_H
#define CS_LOG_H

#include <stdint.h>

#include "common/sh_err.h"

#define CS_LOG_MAX_CHANNEL 64
#define CS_LOG_MAX_DATA (16 << 20) /* bytes of one message */
#define CS_LOG_MAX_COUNT 4096      /* elements of one array in a message */
/* The end of every "the log is corrupt" message. */
#define CS_LOG_FIX "(fix: use an intact copy of the log, or run the experiment again)"

int cs_log_check(const char *path, sh_err *err);
/* 0 if `data` (one message on `channel`) may be handed to its decoder;
 * channels of no project type are not decoded, so they pass. */
/* Whether a channel carries one of the project's types. */
int cs_log_is_project_channel(const char *channel);
/* The simulated time (us) of a message that passed cs_log_message_ok on a
 * project channel other than RUN_INFO: its first field. */
int64_t cs_log_sim_utime(const uint8_t *data);
int cs_log_message_ok(const char *path, int64_t eventnum, const char *channel, const uint8_t *data,
                      int len, sh_err *err);

#endif
