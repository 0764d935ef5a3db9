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
 *     back; the log must end exactly after its last event; every event's
 *     CRC-32 must be the one its CHECKSUM event holds (a block of at most
 *     CS_LOG_CHECK_EVERY events), and the log must end with the CHECKSUM
 *     the writer closes it with, so a log cut at an event boundary is
 *     truncated, not a shorter run;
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

/* Log format 2: CHECKSUM events (lcm_types/log_check_t.lcm) hold the CRC-32
 * of every event; format 1 (before issue 31) had none. */
#define CS_LOG_FORMAT 2
#define CS_LOG_CHECK_EVERY 64 /* events a CHECKSUM covers at most */
#define CS_LOG_MAX_CHANNEL 64
#define CS_LOG_MAX_DATA (16 << 20) /* bytes of one message */
#define CS_LOG_MAX_COUNT 4096      /* elements of one array in a message */
/* The end of every "the log is corrupt" message. */
#define CS_LOG_FIX "(fix: use an intact copy of the log, or run the experiment again)"

int cs_log_check(const char *path, sh_err *err);
/* The CRC-32 of an event's channel name and data (the header's numbering
 * and times are checked by themselves; LCM's tools restamp them when they
 * re-record a log, which must stay valid). */
uint32_t cs_log_event_crc(const char *channel, const uint8_t *data, int32_t datalen);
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
