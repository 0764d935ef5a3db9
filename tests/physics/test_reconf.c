/* Self-reconfiguration as motion: the planned sequence
 * (robots/sequences/crawler-to-quadruped.yaml, tools/reconf/plan.py),
 * executed from rest on the crawler in the Fig. 3 physics (profile
 * ussr-asran, and ussr without USSR's quirks), ends in the target connection
 * graph with the four feet on the ground, and every module of the quadruped
 * then turns a quarter turn when commanded (none locked in a loop); a wrong
 * sequence is reported with the step that failed and why. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "reconf/rc_exec.h"
#include "tp_util.h"

/* The whole sequence takes about 13-16 s under ussr-asran (turn 4.7 s,
 * latch 3.1 s, release 2.1 s, settle 3 s); it must be over well within
 * this.  The quarter-turn test adds 16 turns of about 2.2 s each. */
#define RECONF_LIMIT_S 25.0
#define TURNS_LIMIT_S 90.0
#define CRAWLER_SEQ "robots/sequences/crawler-to-quadruped.yaml"

/* Runs the sequence in 0.05 s communication steps after the robot has
 * settled; returns the final status, *t the seconds it took, and the
 * executor's last message in msg. */
static rc_status run_sequence_for(const char *profile, const char *seq_file, double limit,
                                  double *t, char *msg, size_t len)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml");
    rc_sequence *s = malloc(sizeof *s);
    sh_err err;
    cr_assert_eq(rc_sequence_load(seq_file, m, s, &err), 0, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find(profile));
    tp_run(w, m->settle);
    rc_exec *x = malloc(sizeof *x);
    rc_exec_start(x, s, w);
    rc_status st = RC_RUNNING;
    while (rc_exec_active(x) && rc_exec_elapsed(x, w) < limit) {
        tp_run(w, 0.05);
        st = rc_exec_tick(x, w);
        if (st != RC_RUNNING)
            cr_log_info("%5.2f s  %s", rc_exec_elapsed(x, w), x->msg);
        cr_assert_eq(ph_world_health(w) & PH_HEALTH_FAILED, 0, "physics failed");
    }
    *t = rc_exec_elapsed(x, w);
    snprintf(msg, len, "%s", x->msg);
    ph_world_destroy(w);
    free(x);
    free(s);
    rb_model_free(m);
    return st;
}

static rc_status run_sequence_in(const char *profile, const char *seq_file, double *t,
                                 char *msg, size_t len)
{
    return run_sequence_for(profile, seq_file, RECONF_LIMIT_S, t, msg, len);
}

static rc_status run_sequence(const char *seq_file, double *t, char *msg, size_t len)
{
    return run_sequence_in("ussr-asran", seq_file, t, msg, len);
}

/* The planned sequence read into text (for variants of it). */
static void read_plan(char *text, size_t size)
{
    FILE *in = fopen(CRAWLER_SEQ, "r");
    cr_assert(in);
    size_t n = fread(text, 1, size - 1, in);
    fclose(in);
    text[n] = 0;
}

/* Under ussr-asran the overshoot guard makes the turn stop and go (4.7 s
 * for 180 deg instead of 3.2). */
Test(reconf, crawler_becomes_the_quadruped)
{
    double t;
    char msg[1536];
    rc_status st = run_sequence(CRAWLER_SEQ, &t, msg, sizeof msg);
    cr_assert_eq(st, RC_DONE, "sequence did not reach the target: %s", msg);
    cr_expect_lt(t, RECONF_LIMIT_S);
}

Test(reconf, crawler_becomes_the_quadruped_without_the_quirks)
{
    double t;
    char msg[1536];
    rc_status st = run_sequence_in("ussr", CRAWLER_SEQ, &t, msg, sizeof msg);
    cr_assert_eq(st, RC_DONE, "sequence did not reach the target: %s", msg);
    cr_expect_lt(t, RECONF_LIMIT_S);
}

/* The same sequence with x4 turning the wrong way: y4 swings to the other
 * side of the body and its latch to y3 cannot be made. */
Test(reconf, a_wrong_sense_is_reported_with_its_step)
{
    char text[8192];
    read_plan(text, sizeof text);
    char *p = strstr(text, "x4: -90");
    cr_assert(p, "the planned sequence no longer turns x4 by -90");
    memcpy(p, "x4: +90", 7);
    char path[] = "/tmp/reconf-wrong-XXXXXX";
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    FILE *out = fdopen(fd, "w");
    fputs(text, out);
    fclose(out);
    double t;
    char msg[1536];
    rc_status st = run_sequence(path, &t, msg, sizeof msg);
    unlink(path);
    cr_assert_eq(st, RC_FAILED, "a wrong sequence passed: %s", msg);
    cr_expect(strstr(msg, "step 2 (") && strstr(msg, "did not latch y4.2 - y3.1"),
              "the report does not name step 2 and its latch: %s", msg);
}

/* A sequence written to a temp file. */
static void write_seq(char *path, const char *text)
{
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    FILE *out = fdopen(fd, "w");
    fputs(text, out);
    fclose(out);
}

#define CRAWLER_BUT_Y4                                                         \
    "    - [x1.7, x2.4]\n    - [x1.5, x3.6]\n    - [x1.2, y1.7]\n"               \
    "    - [x2.6, x4.5]\n    - [x2.1, y2.6]\n    - [x3.4, x4.7]\n"               \
    "    - [x3.1, y3.4]\n"

/* Releasing x4.2 lets leg y4 go: the latch opens after 2 s and the graph
 * loses that one connection. */
Test(reconf, a_release_opens_the_latch)
{
    char path[] = "/tmp/reconf-release-XXXXXX";
    write_seq(path, "steps:\n  - {release: x4.2}\ntarget:\n  connections:\n" CRAWLER_BUT_Y4);
    double t;
    char msg[1536];
    rc_status st = run_sequence(path, &t, msg, sizeof msg);
    unlink(path);
    cr_assert_eq(st, RC_DONE, "%s", msg);
    cr_expect(t > MT_DISCONNECT_TIME && t < MT_DISCONNECT_TIME + 0.5, "took %.2f s", t);
}

/* A release of a connector that holds nothing is reported as such. */
Test(reconf, releasing_a_free_connector_is_reported)
{
    char path[] = "/tmp/reconf-free-XXXXXX";
    write_seq(path, "steps:\n  - {release: y4.4}\ntarget:\n  connections:\n" CRAWLER_BUT_Y4);
    double t;
    char msg[1536];
    rc_status st = run_sequence(path, &t, msg, sizeof msg);
    unlink(path);
    cr_assert_eq(st, RC_FAILED, "%s", msg);
    cr_expect(strstr(msg, "step 1 (") && strstr(msg, "y4.4 was not latched"), "%s", msg);
}

/* After the latch y4.2-y3.1 and before the release x4.2 opens it again,
 * the loop x3-y3-y4-x4 is closed: a turn of x3 then is blocked, and reported
 * as such, not after a fixed time. */
Test(reconf, a_turn_in_a_closed_loop_is_reported_blocked)
{
    char text[8192], loop[8300], path[] = "/tmp/reconf-loop-XXXXXX";
    read_plan(text, sizeof text);
    char *p = strstr(text, "  - {release: x4.2}\n");
    cr_assert(p, "the planned sequence no longer releases x4.2 after its latch");
    snprintf(loop, sizeof loop, "%.*s  - {turn: {x3: 90}}\n%s", (int)(p - text), text, p);
    write_seq(path, loop);
    double t;
    char msg[1536];
    rc_status st = run_sequence(path, &t, msg, sizeof msg);
    unlink(path);
    cr_assert_eq(st, RC_FAILED, "a turn in a closed loop passed: %s", msg);
    cr_expect(strstr(msg, "step 3 (") && strstr(msg, "module x3 did not reach its angle") &&
                  strstr(msg, "(blocked)"),
              "the report does not name step 3, x3 and the block: %s", msg);
}

/* The quadruped's eight modules are all free: after the plan (before its
 * settling wait), each module in turn turns a quarter turn and back, and the
 * robot still ends in the target with its four feet down.  A module locked
 * in a loop fails its turn as blocked (the test above). */
Test(reconf, every_module_of_the_quadruped_turns_a_quarter)
{
    static const char *const mods[] = {"x1", "x2", "x3", "x4", "y1", "y2", "y3", "y4"};
    char text[8192], turns[1024] = "", seq[9300], path[] = "/tmp/reconf-free-XXXXXX";
    read_plan(text, sizeof text);
    char *p = strstr(text, "  - {wait: 3}\n");
    cr_assert(p, "the planned sequence no longer ends with a 3 s wait");
    for (int i = 0; i < 8; i++) {
        size_t n = strlen(turns);
        snprintf(turns + n, sizeof turns - n, "  - {turn: {%s: 90}}\n  - {turn: {%s: -90}}\n",
                 mods[i], mods[i]);
    }
    snprintf(seq, sizeof seq, "%.*s%s%s", (int)(p - text), text, turns, p);
    write_seq(path, seq);
    double t;
    char msg[1536];
    rc_status st = run_sequence_for("ussr-asran", path, RECONF_LIMIT_S + TURNS_LIMIT_S, &t, msg,
                                    sizeof msg);
    unlink(path);
    cr_assert_eq(st, RC_DONE, "a module of the quadruped did not turn: %s", msg);
}
