/* cs_watchdog: a deadline on every call into an FMU.
 *
 * An FMU runs in the host's process, so a call that never returns cannot be
 * unwound: the watchdog thread ends the process instead, with its own exit
 * code and message, after flushing the run log (which stays `.part`).  It
 * also ends a run whose FMU call hangs after SIGINT or SIGTERM (the loop
 * can only poll the flag between calls), and reports an FMU that calls
 * exit() rather than letting the run pass for finished.
 *
 * The state is process-wide, like the signal flag it watches: an atexit
 * handler can reach nothing else.  Calls are counted, not timed, so the
 * hot path is a lock and two stores. */
#ifndef CS_WATCHDOG_H
#define CS_WATCHDOG_H

#include <signal.h>

#define CS_EXIT_FMU_HUNG 4   /* an FMU call did not return within --fmu-timeout */
#define CS_EXIT_FMU_EXITED 5 /* an FMU ended the process (exit) during a call */
#define CS_EXIT_FMU_SIGNAL 6 /* an FMU sent SIGINT or SIGTERM to the host's process */
#define CS_FMU_TIMEOUT_DEFAULT 60.0
#define CS_FMU_TIMEOUT_MAX 86400.0

typedef struct {
    double timeout_s;
    volatile int *interrupt; /* the signal flag; NULL: none */
    const char *fmu;         /* for the messages */
    const char *log_part;    /* the log being written, or NULL */
    void (*flush)(void *ctx); /* flushes that log; called from the watchdog thread */
    void *ctx;
} cs_watchdog_opts;

/* Starts the thread; returns 0 or -1 (no thread: the run is refused). */
int cs_watchdog_start(const cs_watchdog_opts *o);
/* Where the log goes, once it is open (the flush runs with the main thread
 * stopped inside an FMU call or in exit(), never during a log write). */
void cs_watchdog_set_log(const char *log_part, void (*flush)(void *ctx), void *ctx);
/* Around each call: `what` (e.g. "fmi2DoStep") of module `name` (index). */
void cs_watchdog_enter(const char *what, const char *name, int module);
void cs_watchdog_leave(void);
/* For the host's SIGINT/SIGTERM handler (async-signal-safe): a signal this
 * process sent itself during an FMU call came from the FMU, so the call is
 * named and the process ends with CS_EXIT_FMU_SIGNAL; any other returns (an
 * interruption from outside). */
void cs_watchdog_signal(int sig, const siginfo_t *si);
/* The run is over: later exits are the host's own. */
void cs_watchdog_stop(void);

#endif
