/* rc_exec: the sequence executor. */
#include "reconf/rc_exec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/sh_math.h"

#define RC_RAD2DEG 57.29577951308232
/* A turn that keeps moving may take this many times its full-speed time
 * (plus RC_TURN_SLACK) before it is called too slow; the margin after a
 * latch's own connect or release time. */
#define RC_TURN_SLOW 4.0
#define RC_TURN_SLACK 3.0
#define RC_LATCH_SLACK 0.1

static const char *mname(const ph_world *w, int m) { return ph_world_model(w)->mod[m].name; }

/* The home angle (pose + whole turns) nearest to the module's angle now. */
static double nearest_home(const ph_world *w, int m)
{
    double pose = ph_world_model(w)->mod[m].pose[0];
    double a = ph_world_joint_angle(w, m, 0);
    return pose + 2 * SH_PI * round((a - pose) / (2 * SH_PI));
}

/* Position mode turns the shortest way round on an endless joint, so a
 * turn's sense is kept by commanding at most a quarter turn ahead of the
 * angle now, until the target is that close. */
static void command(ph_world *w, int m, double target)
{
    double a = ph_world_joint_angle(w, m, 0);
    ph_world_set_command(w, m, 0, PH_MODE_POSITION, a + sh_clamp(target - a, -SH_PI / 2, SH_PI / 2));
}

static void hold(rc_exec *x, ph_world *w, int m, double rad)
{
    x->driven[m] = true;
    x->hold_rad[m] = rad;
    command(w, m, rad);
}

void rc_exec_start(rc_exec *x, const rc_sequence *s, ph_world *w)
{
    memset(x, 0, sizeof *x);
    x->seq = s;
    x->t0 = x->t_step = ph_world_time(w);
    for (int i = 0; i < s->n_hold; i++)
        hold(x, w, s->hold[i], nearest_home(w, s->hold[i]));
    for (int k = 0; k < s->n_step; k++) {
        const rc_step *st = &s->step[k];
        for (int i = 0; i < st->n_turn; i++)
            if (!x->driven[st->turn_mod[i]])
                hold(x, w, st->turn_mod[i], nearest_home(w, st->turn_mod[i]));
        if (st->kind == RC_CONNECT_ALL || st->kind == RC_RELEASE)
            if (!x->driven[st->mod])
                hold(x, w, st->mod, nearest_home(w, st->mod));
    }
}

bool rc_exec_drives(const rc_exec *x, int mod) { return x->seq && x->driven[mod]; }

bool rc_exec_active(const rc_exec *x) { return x->seq && !x->over; }

double rc_exec_elapsed(const rc_exec *x, const ph_world *w) { return ph_world_time(w) - x->t0; }

/* ---- starting a step ------------------------------------------------------ */

static void start_turn(rc_exec *x, ph_world *w, const rc_step *st)
{
    double longest = 0;
    for (int i = 0; i < st->n_turn; i++) {
        int m = st->turn_mod[i];
        hold(x, w, m, x->hold_rad[m] + st->turn_rad[i]);
        longest = fmax(longest, fabs(st->turn_rad[i]));
    }
    double vmax = mt_get(ph_world_model(w)->mod[st->turn_mod[0]].type)->joint[0].max_vel;
    x->deadline = ph_world_time(w) + RC_TURN_SLOW * longest / vmax + RC_TURN_SLACK;
    x->t_moved = ph_world_time(w);
    x->left_rad = INFINITY;
}

static void start_step(rc_exec *x, ph_world *w)
{
    const rc_step *st = &x->seq->step[x->step];
    x->t_step = ph_world_time(w);
    x->started = true;
    sh_err ignored;
    switch (st->kind) {
    case RC_TURN:
        start_turn(x, w, st);
        break;
    case RC_CONNECT_ALL: {
        const mt_type *t = mt_get(ph_world_model(w)->mod[st->mod].type);
        for (int c = 0; c < t->n_conn; c++)
            if (t->conn[c].male && ph_world_conn_state(w, st->mod, c) == PH_CONN_FREE)
                ph_world_connect(w, st->mod, c, &ignored);
        x->deadline = x->t_step + MT_CONNECT_TIME + RC_LATCH_SLACK;
        break;
    }
    case RC_RELEASE:
        /* A refused release (not latched) is reported when the step ends. */
        x->refused = ph_world_disconnect(w, st->mod, st->con, &ignored) != 0;
        x->deadline = x->t_step + MT_DISCONNECT_TIME + RC_LATCH_SLACK;
        break;
    case RC_WAIT:
        x->deadline = x->t_step + st->wait_s;
        break;
    }
}

/* ---- finishing a step ----------------------------------------------------- */

/* fmt takes the step number, the file, the line, `what` and the seconds
 * the step took. */
static void say(rc_exec *x, const ph_world *w, const char *fmt, const char *what)
{
    const rc_step *st = &x->seq->step[x->step];
    snprintf(x->msg, sizeof x->msg, fmt, x->step + 1, x->seq->file, st->line, what,
             ph_world_time(w) - x->t_step);
}

/* Done when every turning module is at its target; failed when none has
 * moved closer for RC_STALL_S (blocked) or at the deadline (too slow),
 * naming the module furthest from its target. */
static rc_status end_turn(rc_exec *x, const ph_world *w, const rc_step *st)
{
    int worst = -1;
    double err = 0, left = 0, now = ph_world_time(w);
    for (int i = 0; i < st->n_turn; i++) {
        int m = st->turn_mod[i];
        double e = fabs(ph_world_joint_angle(w, m, 0) - x->hold_rad[m]);
        left += e;
        if (e > RC_TURN_TOL && e > err)
            err = e, worst = m;
    }
    char what[256];
    if (worst < 0) {
        snprintf(what, sizeof what, "turned %d module%s", st->n_turn, st->n_turn > 1 ? "s" : "");
        say(x, w, "step %d (%s:%d): %s in %.2f s", what);
        return RC_STEP_DONE;
    }
    if (left < x->left_rad - RC_STALL_RAD) {
        x->left_rad = left;
        x->t_moved = now;
    }
    bool stalled = now + 1e-9 >= x->t_moved + RC_STALL_S;
    if (!stalled && now + 1e-9 < x->deadline)
        return RC_RUNNING;
    if (stalled)
        snprintf(what, sizeof what, "module %s did not reach its angle: %.1f deg from it, "
                 "no turning module moved for %.1f s (blocked)", mname(w, worst),
                 err * RC_RAD2DEG, RC_STALL_S);
    else
        snprintf(what, sizeof what, "module %s did not reach its angle: %.1f deg from it, "
                 "still moving (too slow)", mname(w, worst), err * RC_RAD2DEG);
    say(x, w, "step %d (%s:%d) failed: %s after %.2f s", what);
    return RC_FAILED;
}

/* Why latch l is not made: the state of its male end and how far and how
 * askew its female end is. */
static void why_not(const ph_world *w, const rc_link *l, char *out, size_t len)
{
    int pm, pc;
    if (ph_world_attached(w, l->mod[0], l->con[0], &pm, &pc)) {
        snprintf(out, len, "%s.%d latched to %s.%d instead", mname(w, l->mod[0]), l->con[0],
                 mname(w, pm), pc);
        return;
    }
    double p[3], n[3], q[3], qn[3];
    ph_world_conn_world(w, l->mod[0], l->con[0], p, n);
    ph_world_conn_world(w, l->mod[1], l->con[1], q, qn);
    double cosang = sh_clamp(-sh_v3_dot(n, qn), -1, 1);
    snprintf(out, len, "%s.%d is %.1f mm from %s.%d and %.0f deg askew (latching needs %.0f mm "
             "and %.0f deg)", mname(w, l->mod[0]), l->con[0], 1000 * sh_v3_dist(p, q),
             mname(w, l->mod[1]), l->con[1], acos(cosang) * RC_RAD2DEG, 1000 * MT_CONNECT_RANGE,
             MT_ALIGN_MAX_ANGLE * RC_RAD2DEG);
}

static bool made(const ph_world *w, const rc_link *l)
{
    int pm, pc;
    return ph_world_attached(w, l->mod[0], l->con[0], &pm, &pc) && pm == l->mod[1] &&
           pc == l->con[1];
}

static rc_status end_latch(rc_exec *x, const ph_world *w, const rc_step *st)
{
    if (ph_world_time(w) + 1e-9 < x->deadline)
        return RC_RUNNING;
    char what[600];
    if (st->kind == RC_RELEASE) {
        if (x->refused) {
            snprintf(what, sizeof what, "%s.%d was not latched", mname(w, st->mod), st->con);
            say(x, w, "step %d (%s:%d) failed: %s (%.2f s)", what);
            return RC_FAILED;
        }
        if (!ph_world_attached(w, st->mod, st->con, NULL, NULL)) {
            snprintf(what, sizeof what, "released %s.%d", mname(w, st->mod), st->con);
            say(x, w, "step %d (%s:%d): %s in %.2f s", what);
            return RC_STEP_DONE;
        }
        snprintf(what, sizeof what, "%s.%d is still latched", mname(w, st->mod), st->con);
        say(x, w, "step %d (%s:%d) failed: %s after %.2f s", what);
        return RC_FAILED;
    }
    for (int i = 0; i < st->n_expect; i++) {
        if (made(w, &st->expect[i]))
            continue;
        char why[400];
        why_not(w, &st->expect[i], why, sizeof why);
        snprintf(what, sizeof what, "connect_all %s did not latch %s.%d - %s.%d: %s",
                 mname(w, st->mod), mname(w, st->expect[i].mod[0]), st->expect[i].con[0],
                 mname(w, st->expect[i].mod[1]), st->expect[i].con[1], why);
        say(x, w, "step %d (%s:%d) failed: %s after %.2f s", what);
        return RC_FAILED;
    }
    snprintf(what, sizeof what, "connect_all %s made its %d expected latch%s", mname(w, st->mod),
             st->n_expect, st->n_expect == 1 ? "" : "es");
    say(x, w, "step %d (%s:%d): %s in %.2f s", what);
    return RC_STEP_DONE;
}

/* ---- the final check ------------------------------------------------------ */

static rc_status final_check(rc_exec *x, const ph_world *w)
{
    const rc_sequence *s = x->seq;
    double t = rc_exec_elapsed(x, w);
    for (int i = 0; i < s->n_target; i++) {
        if (made(w, &s->target[i]))
            continue;
        char why[400];
        why_not(w, &s->target[i], why, sizeof why);
        snprintf(x->msg, sizeof x->msg, "%s:%d: after %.2f s the target connection %s.%d - %s.%d "
                 "is missing: %s", s->file, s->target[i].line, t, mname(w, s->target[i].mod[0]),
                 s->target[i].con[0], mname(w, s->target[i].mod[1]), s->target[i].con[1], why);
        return RC_FAILED;
    }
    if (ph_world_n_connections(w) != s->n_target) {
        snprintf(x->msg, sizeof x->msg, "%s: after %.2f s the robot has %d connections, the "
                 "target %d", s->file, t, ph_world_n_connections(w), s->n_target);
        return RC_FAILED;
    }
    for (int i = 0; i < s->n_feet; i++) {
        double pos[3], R[9];
        ph_world_module_pose(w, s->feet[i], pos, R);
        if (pos[1] > RC_FOOT_HEIGHT) {
            snprintf(x->msg, sizeof x->msg, "%s: after %.2f s foot %s is off the ground (centre "
                     "%.1f mm up, more than %.0f)", s->file, t, mname(w, s->feet[i]),
                     1000 * pos[1], 1000 * RC_FOOT_HEIGHT);
            return RC_FAILED;
        }
    }
    for (int m = 0; m < ph_world_model(w)->n_mod; m++) {
        bool foot = false;
        for (int i = 0; i < s->n_feet; i++)
            foot |= s->feet[i] == m;
        double pos[3], R[9];
        ph_world_module_pose(w, m, pos, R);
        if (!foot && s->n_feet && pos[1] <= RC_FOOT_HEIGHT) {
            snprintf(x->msg, sizeof x->msg, "%s: after %.2f s module %s, not a foot, touches the "
                     "ground (centre %.1f mm up)", s->file, t, mname(w, m), 1000 * pos[1]);
            return RC_FAILED;
        }
    }
    snprintf(x->msg, sizeof x->msg, "%s: target reached in %.2f s: %d connections, %d feet on "
             "the ground", s->file, t, s->n_target, s->n_feet);
    return RC_DONE;
}

/* The modules go back to their controllers. */
static void finish(rc_exec *x)
{
    x->over = true;
    memset(x->driven, 0, sizeof x->driven);
}

rc_status rc_exec_tick(rc_exec *x, ph_world *w)
{
    if (!x->seq || x->over)
        return RC_RUNNING;
    if (x->step == x->seq->n_step) { /* the step before was the last */
        rc_status r = final_check(x, w);
        finish(x);
        return r;
    }
    /* Controllers may not move a driven module: re-assert the holds. */
    for (int m = 0; m < ph_world_model(w)->n_mod; m++)
        if (x->driven[m])
            command(w, m, x->hold_rad[m]);
    if (!x->started)
        start_step(x, w);
    const rc_step *st = &x->seq->step[x->step];
    bool waiting = ph_world_time(w) + 1e-9 < x->deadline;
    rc_status r = st->kind == RC_TURN   ? end_turn(x, w, st)
                : st->kind == RC_WAIT   ? (waiting ? RC_RUNNING : RC_STEP_DONE)
                                        : end_latch(x, w, st);
    if (r == RC_STEP_DONE && st->kind == RC_WAIT)
        say(x, w, "step %d (%s:%d): %s %.2f s", "waited");
    if (r == RC_FAILED)
        finish(x);
    if (r == RC_STEP_DONE) {
        x->started = false;
        x->step++;
    }
    return r;
}
