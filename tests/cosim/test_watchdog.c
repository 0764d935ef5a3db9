/* The watchdog (cs_watchdog.h) as sim_host/cosim/README.md, "Faults during a
 * run", defines it: a call that does not return within --fmu-timeout ends the
 * process with exit 4 and a message naming the call; calls are counted, not
 * timed, so many short calls outlast the timeout unharmed; an FMU's exit()
 * during a call ends it with exit 5, an exit after the run is the host's
 * own; a call still hanging 1 s after SIGINT/SIGTERM ends it with 130; a
 * crash in a call is one line naming it, then the signal.  Each ending
 * flushes the log.  Every case runs in a child process of its own (the
 * watchdog is process-wide and ends its process). */
#include <criterion/criterion.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cosim/cs_watchdog.h"

static char flushed_path[64];
static volatile int interrupt_flag;

/* The log's flush: leaves a mark the parent can see. */
static void flush_mark(void *ctx)
{
    (void)ctx;
    int fd = open(flushed_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0)
        close(fd);
}

static void start(double timeout_s)
{
    cs_watchdog_opts o = {.timeout_s = timeout_s, .interrupt = &interrupt_flag, .fmu = "x.fmu",
                          .log_part = "DIR/run.lcmlog.part", .flush = flush_mark};
    if (cs_watchdog_start(&o) != 0)
        _exit(99);
}

static void nap(double s)
{
    struct timespec t = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    while (nanosleep(&t, &t) != 0)
        ;
}

typedef struct {
    int status;
    double seconds;
    char err[2048];
    int flushed;
} outcome;

/* Runs body in a child with its stderr into a pipe; the child's exit code
 * is 0 when body returns. */
static outcome run_child(void (*body)(void))
{
    outcome r = {0};
    snprintf(flushed_path, sizeof flushed_path, "/tmp/cs-watchdog-%d", (int)getpid());
    unlink(flushed_path);
    int fd[2];
    cr_assert_eq(pipe(fd), 0);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    pid_t pid = fork();
    cr_assert_geq(pid, 0);
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], STDERR_FILENO);
        body();
        _exit(0); /* no sanitiser's exit report: stderr is the watchdog's alone */
    }
    close(fd[1]);
    size_t n = 0;
    ssize_t k;
    while ((k = read(fd[0], r.err + n, sizeof r.err - 1 - n)) > 0)
        n += (size_t)k;
    close(fd[0]);
    cr_assert_eq(waitpid(pid, &r.status, 0), pid);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r.seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    r.flushed = access(flushed_path, F_OK) == 0;
    unlink(flushed_path);
    return r;
}

static int exit_code(const outcome *r)
{
    return WIFEXITED(r->status) ? WEXITSTATUS(r->status) : -1;
}

static void hang_in_a_step(void)
{
    start(0.3);
    cs_watchdog_enter("fmi2DoStep", "x4", 3);
    nap(30);
}

Test(watchdog, a_call_that_does_not_return_ends_the_run_with_exit_4)
{
    outcome r = run_child(hang_in_a_step);
    cr_expect_eq(exit_code(&r), CS_EXIT_FMU_HUNG, "status %#x: %s", r.status, r.err);
    cr_expect(strstr(r.err, "sim_host: error: x.fmu: fmi2DoStep of module x4 (3) has not returned "
                            "within --fmu-timeout 0.3 s"), "%s", r.err);
    cr_expect(strstr(r.err, "the log so far is DIR/run.lcmlog.part and no summary was written"), "%s",
              r.err);
    cr_expect(r.flushed, "the log was not flushed");
    cr_expect(r.seconds > 0.3 && r.seconds < 10, "ended after %.2f s", r.seconds);
}

/* 40 calls of 20 ms: 0.8 s in all, each well within 0.3 s. */
static void many_short_calls(void)
{
    start(0.3);
    for (int k = 0; k < 40; k++) {
        cs_watchdog_enter("fmi2DoStep", "x1", 0);
        nap(0.02);
        cs_watchdog_leave();
    }
    cs_watchdog_stop();
}

Test(watchdog, calls_are_counted_not_timed_together)
{
    outcome r = run_child(many_short_calls);
    cr_expect_eq(exit_code(&r), 0, "status %#x: %s", r.status, r.err);
    cr_expect(!strstr(r.err, "sim_host:"), "%s", r.err);
}

/* Between calls nothing is watched: a host's own pause is no hang. */
static void pause_between_calls(void)
{
    start(0.2);
    cs_watchdog_enter("fmi2Instantiate", "x1", 0);
    cs_watchdog_leave();
    nap(0.6);
    cs_watchdog_stop();
}

Test(watchdog, time_outside_fmu_calls_is_not_watched)
{
    outcome r = run_child(pause_between_calls);
    cr_expect_eq(exit_code(&r), 0, "status %#x: %s", r.status, r.err);
}

static void exit_in_a_step(void)
{
    start(60);
    cs_watchdog_enter("fmi2DoStep", "x4", 3);
    exit(0); /* the FMU's exit(0) */
}

Test(watchdog, an_fmu_that_calls_exit_ends_the_run_with_exit_5)
{
    outcome r = run_child(exit_in_a_step);
    cr_expect_eq(exit_code(&r), CS_EXIT_FMU_EXITED, "status %#x: %s", r.status, r.err);
    cr_expect(strstr(r.err, "x.fmu: the FMU ended the process (exit) during fmi2DoStep of module x4 "
                            "(3); the run did not finish (exit 5)"), "%s", r.err);
    cr_expect(r.flushed, "the log was not flushed");
}

static void exit_after_the_run(void)
{
    start(60);
    cs_watchdog_enter("fmi2FreeInstance", "x1", 0);
    cs_watchdog_leave();
    cs_watchdog_stop();
    exit(0);
}

Test(watchdog, an_exit_after_the_run_is_the_hosts_own)
{
    outcome r = run_child(exit_after_the_run);
    cr_expect_eq(exit_code(&r), 0, "status %#x: %s", r.status, r.err);
    cr_expect(!strstr(r.err, "sim_host:"), "%s", r.err);
}

/* The signal flag set (as the host's SIGINT handler does) while a call
 * hangs: the run ends 1 s later, long before the 60 s timeout. */
static void interrupted_while_hanging(void)
{
    start(60);
    cs_watchdog_enter("fmi2DoStep", "x4", 3);
    interrupt_flag = 1;
    nap(30);
}

Test(watchdog, a_call_hanging_after_an_interrupt_ends_the_run_1_s_later)
{
    outcome r = run_child(interrupted_while_hanging);
    cr_expect_eq(exit_code(&r), 130, "status %#x: %s", r.status, r.err);
    cr_expect(strstr(r.err, "sim_host: interrupted, and fmi2DoStep of module x4 (3) had not returned "
                            "1 s later"), "%s", r.err);
    cr_expect(r.flushed, "the log was not flushed");
    cr_expect(r.seconds >= 1.0 && r.seconds < 10, "ended after %.2f s", r.seconds);
}

static void crash_in_a_step(void)
{
    start(60);
    cs_watchdog_enter("fmi2DoStep", "x4", 3);
    raise(SIGSEGV);
}

Test(watchdog, a_crash_in_a_call_is_named_and_the_process_dies_of_its_signal)
{
    outcome r = run_child(crash_in_a_step);
#if defined(__SANITIZE_ADDRESS__)
    /* the previous handler is AddressSanitizer's: it reports and exits */
    cr_expect(!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0, "status %#x: %s", r.status, r.err);
#else
    cr_expect(WIFSIGNALED(r.status) && WTERMSIG(r.status) == SIGSEGV, "status %#x: %s", r.status, r.err);
#endif
    cr_expect(strstr(r.err, "sim_host: error: x.fmu: the FMU crashed (SIGSEGV) during fmi2DoStep of "
                            "module x4 (3); the run did not finish"), "%s", r.err);
}
