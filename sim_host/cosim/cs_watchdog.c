/* cs_watchdog: a deadline on every call into an FMU. */
/* sigaltstack() and SA_ONSTACK are XSI. */
#define _XOPEN_SOURCE 700
#include "cosim/cs_watchdog.h"

#include <pthread.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#define POLL_NS 20000000L      /* 20 ms between looks */
#define INTERRUPT_GRACE_S 1.0  /* a call may finish this long after Ctrl-C */

/* Process-wide (cs_watchdog.h says why); every field is read and written
 * under mu. */
static struct {
    pthread_mutex_t mu;
    pthread_t thread;
    bool active;
    cs_watchdog_opts o;
    bool in_call;
    unsigned long seq;       /* calls entered so far */
    const char *what, *name;
    int module;
    bool atexit_set;
} W = {.mu = PTHREAD_MUTEX_INITIALIZER};

static double mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *log_note(void)
{
    return W.o.log_part ? W.o.log_part : "(no run log was open)";
}

/* Ends the process from the watchdog thread or the atexit handler, with mu
 * held: the main thread is stopped in a call or in exit(), so nothing else
 * writes the log while it is flushed. */
static void end_process(int code)
{
    if (W.o.flush)
        W.o.flush(W.o.ctx);
    _exit(code);
}

/* "fmi2DoStep of module x1 (0)", or the call alone outside a module. */
static const char *call_name(char *buf, size_t n)
{
    if (!W.what)
        snprintf(buf, n, "no FMU call");
    else if (W.module < 0 || !W.name)
        snprintf(buf, n, "%s", W.what);
    else
        snprintf(buf, n, "%s of module %s (%d)", W.what, W.name, W.module);
    return buf;
}

static void fire_hung(void)
{
    char call[160];
    fprintf(stderr, "sim_host: error: %s: %s has not returned within --fmu-timeout %g s; the run "
            "stops (exit %d), the log so far is %s and no summary was written (fix: correct the "
            "FMU, or give a longer --fmu-timeout if its calls really take that long)\n",
            W.o.fmu, call_name(call, sizeof call), W.o.timeout_s, CS_EXIT_FMU_HUNG, log_note());
    end_process(CS_EXIT_FMU_HUNG);
}

static void fire_interrupted(void)
{
    char call[160];
    fprintf(stderr, "sim_host: interrupted, and %s had not returned %g s later; the run stops, the "
            "log so far is %s and no summary was written\n", call_name(call, sizeof call),
            INTERRUPT_GRACE_S, log_note());
    end_process(130);
}

static void *watch(void *unused)
{
    (void)unused;
    unsigned long seen = 0;
    double since = mono(), interrupted_at = -1;
    for (;;) {
        struct timespec nap = {0, POLL_NS};
        nanosleep(&nap, NULL);
        pthread_mutex_lock(&W.mu);
        if (!W.active) {
            pthread_mutex_unlock(&W.mu);
            return NULL;
        }
        double now = mono();
        if (!W.in_call || W.seq != seen) {
            seen = W.seq;
            since = now;
        } else if (now - since > W.o.timeout_s) {
            fire_hung();
        }
        if (W.o.interrupt && *W.o.interrupt) {
            if (interrupted_at < 0)
                interrupted_at = now;
            double from = since > interrupted_at ? since : interrupted_at;
            if (W.in_call && now - from > INTERRUPT_GRACE_S)
                fire_interrupted();
        }
        pthread_mutex_unlock(&W.mu);
    }
}

/* An FMU that calls exit() must not pass for a finished run (exit code 0,
 * a log without its end). */
static void at_exit(void)
{
    pthread_mutex_lock(&W.mu);
    if (!W.active) {
        pthread_mutex_unlock(&W.mu);
        return;
    }
    char call[160], what[700];
    if (W.o.log_part)
        snprintf(what, sizeof what, "; the run did not finish (exit %d), the log so far is %s and "
                 "no summary was written", CS_EXIT_FMU_EXITED, W.o.log_part);
    else /* before a run's log (or in --check-fmu) */
        snprintf(what, sizeof what, " (exit %d); nothing was written", CS_EXIT_FMU_EXITED);
    fprintf(stderr, "sim_host: error: %s: the FMU ended the process (exit) %s %s%s (fix: correct "
            "the FMU: it must return fmi2Error rather than exit)\n", W.o.fmu,
            W.in_call ? "during" : "after", call_name(call, sizeof call), what);
    end_process(CS_EXIT_FMU_EXITED);
}

/* ---- a crash inside an FMU call --------------------------------------- */

/* The signals of a crash; the process still dies of the signal (a sweep
 * records it), after one line that names the call.  The handler may only
 * use async-signal-safe calls: it builds the line by hand and write()s it. */
static const int CRASH_SIGNALS[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
#define N_CRASH ((int)(sizeof CRASH_SIGNALS / sizeof CRASH_SIGNALS[0]))
static struct sigaction previous[N_CRASH];
static char crash_line[1200];

static size_t put(size_t at, const char *s)
{
    size_t n = strlen(s);
    if (at + n >= sizeof crash_line)
        n = sizeof crash_line - 1 - at;
    memcpy(crash_line + at, s, n);
    return at + n;
}

static size_t put_int(size_t at, int v)
{
    char digits[16], *p = digits + sizeof digits;
    unsigned u = v < 0 ? 0u - (unsigned)v : (unsigned)v;
    *--p = 0;
    do
        *--p = (char)('0' + u % 10);
    while (u /= 10);
    if (v < 0)
        *--p = '-';
    return put(at, p);
}

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    default: return "SIGABRT";
    }
}

/* " during fmi2DoStep of module x1 (0)" into crash_line at `at`. */
static size_t put_call(size_t at)
{
    at = put(put(at, " during "), W.what);
    if (W.name && W.module >= 0) {
        at = put(put(at, " of module "), W.name);
        at = put(put_int(put(at, " ("), W.module), ")");
    }
    return at;
}

/* A fault at an address just below the main thread's stack: the stack ran
 * out (the handler runs on its own stack, so it can still say so). */
static uintptr_t stack_base, stack_limit;

static bool stack_overflow(int sig, const siginfo_t *si)
{
    uintptr_t a = (uintptr_t)si->si_addr;
    return sig == SIGSEGV && si->si_code > 0 && a < stack_base && stack_base - a <= stack_limit;
}

static void on_crash(int sig, siginfo_t *si, void *uc)
{
    (void)uc;
    int k = 0;
    while (k < N_CRASH - 1 && CRASH_SIGNALS[k] != sig)
        k++;
    if (W.active && W.in_call && W.what) { /* the main thread is stopped in the call */
        size_t at = put(0, "sim_host: error: ");
        at = put(at, W.o.fmu);
        at = put(at, ": the FMU crashed (");
        at = put(at, signal_name(sig));
        at = put(at, stack_overflow(sig, si) ? ", a stack overflow)" : ")");
        at = put_call(at);
        at = put(at, "; the run did not finish, the log so far is ");
        at = put(at, log_note());
        at = put(at, " and no summary was written (fix: correct the FMU)\n");
        ssize_t ignored = write(STDERR_FILENO, crash_line, at);
        (void)ignored;
    }
    /* The previous disposition takes over (the default kills; a
     * sanitiser's handler reports): a fault re-executes, a sent signal
     * (abort, raise, kill) is sent again. */
    sigaction(sig, &previous[k], NULL);
    if (si->si_code <= 0 || sig == SIGABRT)
        raise(sig);
}

void cs_watchdog_signal(int sig, const siginfo_t *si)
{
    /* si_code <= 0: sent by kill(), raise() or sigqueue(), not the kernel */
    if (!(W.active && W.in_call && W.what) || si->si_code > 0 || si->si_pid != getpid())
        return;
    size_t at = put(put(0, "sim_host: error: "), W.o.fmu);
    at = put(put(put(at, ": the FMU sent "), sig == SIGINT ? "SIGINT" : "SIGTERM"),
             " to the host's own process");
    at = put_call(at);
    at = put(at, "; the run did not finish (exit ");
    at = put(put_int(at, CS_EXIT_FMU_SIGNAL), "), the log so far is ");
    at = put(at, log_note());
    at = put(at, " and no summary was written (fix: correct the FMU: it must return fmi2Error "
                 "rather than signal its host)\n");
    ssize_t ignored = write(STDERR_FILENO, crash_line, at);
    (void)ignored;
    _exit(CS_EXIT_FMU_SIGNAL);
}

/* The crash handler's own stack: one that overflowed cannot run it. */
static char alt_stack[64 * 1024];

static void catch_crashes(void)
{
    stack_t ss = {.ss_sp = alt_stack, .ss_size = sizeof alt_stack};
    int here;
    struct rlimit rl;
    stack_base = (uintptr_t)&here;
    stack_limit = getrlimit(RLIMIT_STACK, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY
                      ? (uintptr_t)rl.rlim_cur + 65536 : (uintptr_t)1 << 30;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = on_crash;
    sa.sa_flags = SA_SIGINFO | (sigaltstack(&ss, NULL) == 0 ? SA_ONSTACK : 0);
    sigemptyset(&sa.sa_mask);
    for (int k = 0; k < N_CRASH; k++)
        sigaction(CRASH_SIGNALS[k], &sa, &previous[k]);
}

/* ---- starting and stopping ------------------------------------------- */

int cs_watchdog_start(const cs_watchdog_opts *o)
{
    pthread_mutex_lock(&W.mu);
    W.o = *o;
    W.in_call = false;
    W.what = W.name = NULL;
    W.module = -1;
    if (!W.atexit_set && atexit(at_exit) == 0) {
        W.atexit_set = true;
        catch_crashes();
    }
    /* Signals go to the main thread, whose system calls they interrupt. */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int rc = W.atexit_set ? pthread_create(&W.thread, NULL, watch, NULL) : -1;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    W.active = rc == 0;
    pthread_mutex_unlock(&W.mu);
    return rc == 0 ? 0 : -1;
}

void cs_watchdog_set_log(const char *log_part, void (*flush)(void *ctx), void *ctx)
{
    pthread_mutex_lock(&W.mu);
    W.o.log_part = log_part;
    W.o.flush = flush;
    W.o.ctx = ctx;
    pthread_mutex_unlock(&W.mu);
}

void cs_watchdog_enter(const char *what, const char *name, int module)
{
    pthread_mutex_lock(&W.mu);
    W.in_call = true;
    W.seq++;
    W.what = what;
    W.name = name;
    W.module = module;
    pthread_mutex_unlock(&W.mu);
}

void cs_watchdog_leave(void)
{
    pthread_mutex_lock(&W.mu);
    W.in_call = false;
    pthread_mutex_unlock(&W.mu);
}

void cs_watchdog_stop(void)
{
    pthread_mutex_lock(&W.mu);
    bool was = W.active;
    W.active = false;
    pthread_mutex_unlock(&W.mu);
    if (was)
        pthread_join(W.thread, NULL);
}
