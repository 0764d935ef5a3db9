/* cs_replay: log-driven replay of a run's controllers. */
#include "cosim/cs_replay.h"

#include <lcm/eventlog.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cosim/cs_controller.h"
#include "cosim/cs_log.h"
#include "cosim/cs_path.h"
#include "cosim/cs_record.h"
#include "fmu/fi_fmu.h"
#include "gaitlearn_commands_t.h"
#include "gaitlearn_joints_t.h"
#include "gaitlearn_learner_state_t.h"
#include "gaitlearn_module_input_t.h"
#include "gaitlearn_neighbour_msg_t.h"
#include "gaitlearn_run_info_t.h"
#include "robot/rb_model.h"

typedef struct {
    int64_t t;
    int module, con;
    int32_t payload;
} sent;

typedef struct {
    int64_t t;
    int module;
    int32_t iteration;
    int n_choice, n_q;
    int16_t choice[CS_MAX_CHOICES];
    double q[CS_MAX_Q];
} state;

/* Growable arrays of the recorded traffic, in log order. */
#define VEC(T) struct { T *v; size_t n, cap; }
typedef VEC(gaitlearn_module_input_t) inputs_vec;
typedef VEC(sent) sent_vec;
typedef VEC(state) state_vec;
typedef struct {
    int64_t t;
    float *angle;
} joints;
typedef VEC(joints) joints_vec;
typedef struct {
    int64_t t;
    int n;
    int32_t *mode;
    double *command;
} commands;
typedef VEC(commands) commands_vec;

#define PUSH(vec, item)                                                          \
    do {                                                                         \
        if ((vec).n == (vec).cap) {                                              \
            size_t cap_ = (vec).cap ? 2 * (vec).cap : 256;                       \
            void *p_ = realloc((vec).v, cap_ * sizeof *(vec).v);                 \
            if (!p_)                                                             \
                goto oom;                                                        \
            (vec).v = p_;                                                        \
            (vec).cap = cap_;                                                    \
        }                                                                        \
        (vec).v[(vec).n++] = (item);                                             \
    } while (0)

typedef struct {
    gaitlearn_run_info_t info;
    int has_info;
    inputs_vec in;
    sent_vec out;
    state_vec st;
    joints_vec jt;
    commands_vec cm;
    int64_t end;
    long rewards;      /* REWARD events: a run logs one per iteration it finished */
} recording;

static void free_recording(recording *rec)
{
    if (rec->has_info)
        gaitlearn_run_info_t_decode_cleanup(&rec->info);
    free(rec->in.v);
    free(rec->out.v);
    free(rec->st.v);
    for (size_t i = 0; i < rec->jt.n; i++)
        free(rec->jt.v[i].angle);
    free(rec->jt.v);
    for (size_t i = 0; i < rec->cm.n; i++) {
        free(rec->cm.v[i].mode);
        free(rec->cm.v[i].command);
    }
    free(rec->cm.v);
}

/* RUN_INFO comes first and says what the run was; everything after it
 * must fit that (module numbers, the run's length). */
static int check_info(const gaitlearn_run_info_t *in, const char *path, sh_err *err)
{
    if (!(in->period_s >= 0.01 && in->period_s <= 1e4) ||
        !(in->comm_step_s >= 1e-4 && in->comm_step_s <= 10))
        return sh_err_set(err, path, 0, "RUN_INFO has period %g s and comm_step %g s, outside "
                          "[0.01, 1e4] and [1e-4, 10]: the log is corrupt " CS_LOG_FIX, in->period_s,
                          in->comm_step_s);
    if (in->iterations < 1 || in->iterations > 10000000 || in->n_modules < 1 ||
        in->n_modules > RB_MAX_MODULES)
        return sh_err_set(err, path, 0, "RUN_INFO has %d iterations and %d modules, outside "
                          "[1, 1e7] and [1, %d]: the log is corrupt " CS_LOG_FIX, (int)in->iterations,
                          (int)in->n_modules, RB_MAX_MODULES);
    double steps = in->period_s / in->comm_step_s;
    if (fabs(steps - round(steps)) > 1e-6 * steps)
        return sh_err_set(err, path, 0, "RUN_INFO has period %g s, not a whole number of its "
                          "communication steps of %g s: the log is corrupt " CS_LOG_FIX,
                          in->period_s, in->comm_step_s);
    if (in->seed < 0 || in->seed > 2147483647)
        return sh_err_set(err, path, 0, "RUN_INFO has seed %lld, outside [0, 2147483647]: the log "
                          "is corrupt " CS_LOG_FIX, (long long)in->seed);
    return 0;
}

/* Replay steps up to the log's last event; the log must show the run got
 * there.  A run logs a REWARD at the end of every iteration, so a last
 * event more than one period after the last REWARD was not written by a
 * run, and would make replay step for as long as the forger liked. */
static int check_extent(const recording *rec, const char *path, sh_err *err)
{
    int64_t period_us = llround(rec->info.period_s * 1e6);
    if (rec->end <= (rec->rewards + 1) * period_us)
        return 0;
    return sh_err_set(err, path, 0, "the log's last event is at t = %.3f s, but it holds only %ld "
                      "REWARD events (one per iteration of %g s): the log is corrupt " CS_LOG_FIX,
                      (double)rec->end * 1e-6, rec->rewards, rec->info.period_s);
}

static int bad_event(const lcm_eventlog_event_t *ev, const char *path, const char *what,
                     sh_err *err)
{
    return sh_err_set(err, path, 0, "event %lld on channel %s %s: the log is corrupt " CS_LOG_FIX,
                      (long long)ev->eventnum, ev->channel, what);
}

static int take_event(recording *rec, const lcm_eventlog_event_t *ev, const char *path,
                      sh_err *err)
{
    const char *ch = ev->channel;
    void *d = ev->data;
    int n = ev->datalen;
    if (cs_log_message_ok(path, ev->eventnum, ch, d, n, err))
        return -1;
    if (!rec->has_info) {
        if (strcmp(ch, "RUN_INFO") != 0)
            return sh_err_set(err, path, 0, "the first event is on channel %s, not RUN_INFO: not "
                              "a log written by sim_host (fix: give the run.lcmlog of a run)", ch);
        if (gaitlearn_run_info_t_decode(d, 0, n, &rec->info) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        rec->has_info = 1;
        return check_info(&rec->info, path, err);
    }
    const gaitlearn_run_info_t *info = &rec->info;
    int64_t end = (int64_t)info->iterations * llround(info->period_s * 1e6);
    if (!cs_log_is_project_channel(ch))
        return 0;
    /* The simulated time inside the message, not the event's timestamp: a
     * log re-recorded by lcm-logger or lcm-logplayer is stamped with
     * wall-clock times.  Every type but RUN_INFO's starts with sim_utime. */
    int64_t t = cs_log_sim_utime(d);
    if (t < 0 || t > end)
        return bad_event(ev, path, "is outside the run's planned iterations", err);
    if (t > rec->end)
        rec->end = t;
    rec->rewards += strcmp(ch, "REWARD") == 0;
    if (strcmp(ch, "INPUT") == 0) {
        gaitlearn_module_input_t m;
        if (gaitlearn_module_input_t_decode(d, 0, n, &m) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        if (m.module < 0 || m.module >= info->n_modules)
            return bad_event(ev, path, "names a module the run does not have", err);
        PUSH(rec->in, m);
    } else if (strcmp(ch, "NEIGHBOUR") == 0) {
        gaitlearn_neighbour_msg_t m;
        if (gaitlearn_neighbour_msg_t_decode(d, 0, n, &m) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        if (m.sender_module < 0 || m.sender_module >= info->n_modules)
            return bad_event(ev, path, "names a module the run does not have", err);
        PUSH(rec->out, ((sent){m.sim_utime, m.sender_module, m.sender_connector, m.payload}));
    } else if (strcmp(ch, "LEARNER") == 0) {
        gaitlearn_learner_state_t m;
        if (gaitlearn_learner_state_t_decode(d, 0, n, &m) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        state s = {m.sim_utime, m.module, m.iteration, m.n_choices, m.n_q, {0}, {0}};
        bool fits = m.n_choices >= 0 && m.n_choices <= CS_MAX_CHOICES && m.n_q >= 0 &&
                    m.n_q <= CS_MAX_Q && m.module >= 0 && m.module < info->n_modules;
        if (fits) {
            memcpy(s.choice, m.choice, sizeof *s.choice * (size_t)m.n_choices);
            memcpy(s.q, m.q, sizeof *s.q * (size_t)m.n_q);
        }
        gaitlearn_learner_state_t_decode_cleanup(&m);
        if (!fits)
            return bad_event(ev, path, "has a module or a state size out of range", err);
        PUSH(rec->st, s);
    } else if (strcmp(ch, "JOINTS") == 0) {
        gaitlearn_joints_t m;
        if (gaitlearn_joints_t_decode(d, 0, n, &m) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        if (m.n_modules != info->n_modules) {
            gaitlearn_joints_t_decode_cleanup(&m);
            return bad_event(ev, path, "has a different number of modules than RUN_INFO", err);
        }
        joints j = {m.sim_utime, m.angle};
        m.angle = NULL; /* ownership moves into the recording */
        m.n_modules = 0;
        PUSH(rec->jt, j);
    } else if (strcmp(ch, "COMMANDS") == 0) {
        gaitlearn_commands_t m;
        if (gaitlearn_commands_t_decode(d, 0, n, &m) < 0)
            return bad_event(ev, path, "cannot be decoded", err);
        commands c = {m.sim_utime, m.n_values, m.mode, m.command};
        m.mode = NULL; /* ownership moves into the recording */
        m.command = NULL;
        m.n_values = 0;
        PUSH(rec->cm, c);
    }
    return 0;
oom:
    return sh_err_set(err, path, 0, "event %lld on channel %s does not fit in memory",
                      (long long)ev->eventnum, ch);
}

static int read_log(const char *path, recording *rec, sh_err *err)
{
    if (cs_log_check(path, err))
        return -1;
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log)
        return sh_err_set(err, path, 0, "cannot open the log (fix: give the run.lcmlog of a run)");
    lcm_eventlog_event_t *ev;
    int rc = 0;
    while (rc == 0 && (ev = lcm_eventlog_read_next_event(log))) {
        rc = take_event(rec, ev, path, err);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if (rc == 0 && !rec->has_info)
        rc = sh_err_set(err, path, 0, "no RUN_INFO message: not a log written by sim_host "
                          "(fix: give the run.lcmlog of a run)");
    return rc ? rc : check_extent(rec, path, err);
}

/* ---- comparing ------------------------------------------------------------ */

static const char *var_name(const fi_fmu *f, fmi2ValueReference vr, fi_type type)
{
    for (size_t i = 0; i < fi_fmu_var_count(f); i++) {
        const fi_var *v = fi_fmu_var_at(f, i);
        if (v->vr == vr && v->type == type)
            return v->name;
    }
    return "?";
}

static void diverge(cs_replay_result *r, const recording *rec, int64_t t, int module,
                    const char *variable, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));

static void diverge(cs_replay_result *r, const recording *rec, int64_t t, int module,
                    const char *variable, const char *fmt, ...)
{
    r->diverged = true;
    r->time = (double)t * 1e-6;
    r->module = module;
    snprintf(r->module_name, sizeof r->module_name, "%s",
             module >= 0 && module < rec->info.n_modules ? rec->info.module_names[module] : "?");
    snprintf(r->variable, sizeof r->variable, "%s", variable);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->detail, sizeof r->detail, fmt, ap);
    va_end(ap);
}

static void compare_state(cs_replay_result *r, const recording *rec, const fi_fmu *f,
                          cs_controller *c, int m, int64_t now, size_t *next)
{
    int16_t choice[CS_MAX_CHOICES];
    double q[CS_MAX_Q];
    cs_controller_state(c, choice, q);
    if (*next >= rec->st.n || rec->st.v[*next].t != now || rec->st.v[*next].module != m)
        return diverge(r, rec, now, m, "iteration", "replay starts iteration %d; the log has no "
                       "learner state for it", (int)c->iteration);
    const state *s = &rec->st.v[(*next)++];
    r->states_checked++;
    if (s->n_choice != c->n_choice || s->n_q != c->n_q)
        return diverge(r, rec, now, m, "iteration", "the log's learner state has %d choices and %d "
                       "values; this FMU's has %d and %d", s->n_choice, s->n_q, c->n_choice, c->n_q);
    if (s->iteration != c->iteration)
        return diverge(r, rec, now, m, "iteration", "replay %d, log %d", (int)c->iteration,
                       (int)s->iteration);
    for (int k = 0; k < c->n_choice; k++)
        if (choice[k] != s->choice[k])
            return diverge(r, rec, now, m, var_name(f, c->vr_choice[k], FI_INTEGER),
                           "replay %d, log %d", choice[k], s->choice[k]);
    for (int k = 0; k < c->n_q; k++)
        if (q[k] != s->q[k])
            return diverge(r, rec, now, m, var_name(f, c->vr_q[k], FI_REAL),
                           "replay %.17g, log %.17g", q[k], s->q[k]);
}

static void compare_sent(cs_replay_result *r, const recording *rec, int m, int con,
                         int32_t payload, int64_t now, size_t *next)
{
    char var[24];
    snprintf(var, sizeof var, "msg_out[%d]", con + 1);
    const sent *s = *next < rec->out.n ? &rec->out.v[*next] : NULL;
    if (!s || s->t != now || s->module != m || s->con != con)
        return diverge(r, rec, now, m, var, "replay sends %d; the log has no such message",
                       (int)payload);
    (*next)++;
    r->messages_checked++;
    if (s->payload != payload)
        diverge(r, rec, now, m, var, "replay %d, log %d", (int)payload, (int)s->payload);
}

/* The run logs COMMANDS at its first step and whenever a command changed,
 * so the last one at or before `now` is what every module commanded. */
static void compare_commands(cs_replay_result *r, const recording *rec, const fi_fmu *f,
                             const cs_controller *c, int m, int at, const commands *want,
                             const fmi2Integer *mode, const fmi2Real *cmd, int64_t now)
{
    for (int k = 0; k < c->n_act; k++) {
        if (mode[k] != want->mode[at + k])
            return diverge(r, rec, now, m, var_name(f, c->vr_mode[k], FI_INTEGER),
                           "replay %d, log %d", (int)mode[k], (int)want->mode[at + k]);
        if (cmd[k] != want->command[at + k])
            return diverge(r, rec, now, m, var_name(f, c->vr_command[k], FI_REAL),
                           "replay %.17g, log %.17g", cmd[k], want->command[at + k]);
    }
    r->commands_checked++;
}

/* ---- the replay loop --------------------------------------------------------- */

typedef struct {
    size_t in, out, st, jt, cm;
} cursors;

/* The COMMANDS in force at `now`, or NULL (a log written before sim_host
 * logged commands has none: nothing to compare).  A log that has them must
 * have them from the first step on, for the modules this replay drives. */
static const commands *commands_at(cs_replay_result *r, const recording *rec,
                                   const cs_controller *ctl, int n, int64_t now, cursors *cur)
{
    if (cur->cm < rec->cm.n && rec->cm.v[cur->cm].t == now)
        cur->cm++;
    if (rec->cm.n == 0)
        return NULL;
    if (cur->cm == 0) {
        diverge(r, rec, now, 0, "command", "the log has no actuator commands for the run's "
                "first step");
        return NULL;
    }
    const commands *want = &rec->cm.v[cur->cm - 1];
    int values = 0;
    for (int i = 0; i < n; i++)
        values += ctl[i].n_act;
    if (want->n != values) {
        diverge(r, rec, want->t, 0, "command", "the log's COMMANDS hold %d actuator commands; "
                "this FMU's controllers of the robot give %d", want->n, values);
        return NULL;
    }
    return want;
}

static void replay_step(cs_replay_result *r, const recording *rec, const fi_fmu *f,
                        cs_controller *ctl, int n, int64_t now, double t, double h, cursors *cur)
{
    int32_t msgs[CS_MAX_CONNECTORS];
    for (int i = 0; i < n && !r->diverged; i++) {
        const gaitlearn_module_input_t *in = NULL;
        if (cur->in < rec->in.n && rec->in.v[cur->in].sim_utime == now &&
            rec->in.v[cur->in].module == i)
            in = &rec->in.v[cur->in++];
        memset(msgs, 0, sizeof msgs);
        if (in)
            memcpy(msgs, in->msg_in, sizeof msgs);
        double angle = 0;
        if (cur->jt < rec->jt.n && rec->jt.v[cur->jt].t == now)
            angle = rec->jt.v[cur->jt].angle[i];
        else if (ctl[i].reads_angle)
            return diverge(r, rec, now, i, "angle", "the controller reads its joint angle; the "
                           "log has none for this step");
        int32_t it = in ? in->reward_iteration : 0;
        double reward = in ? in->reward : 0;
        cs_controller_inputs(&ctl[i], in && in->has_reward ? &it : NULL, &reward, angle, msgs);
    }
    if (cur->jt < rec->jt.n && rec->jt.v[cur->jt].t == now)
        cur->jt++;
    const commands *want = commands_at(r, rec, ctl, n, now, cur);
    for (int i = 0, at = 0; i < n && !r->diverged; at += ctl[i++].n_act) {
        cs_controller *c = &ctl[i];
        fmi2Integer mode[CS_MAX_JOINTS], out[CS_MAX_CONNECTORS];
        fmi2Real cmd[CS_MAX_JOINTS];
        int32_t before = c->iteration;
        if (cs_controller_step(c, t, h) > fmi2Warning ||
            cs_controller_outputs(c, mode, cmd, out) > fmi2Warning)
            return diverge(r, rec, now, i, "fmi2DoStep", "the FMU failed: %s",
                           fi_inst_last_message(c->inst));
        for (int k = 0; k < c->n_conn && !r->diverged; k++)
            if (out[k])
                compare_sent(r, rec, i, k, out[k], now, &cur->out);
        if (!r->diverged && want)
            compare_commands(r, rec, f, c, i, at, want, mode, cmd, now);
        if (!r->diverged && c->iteration != before)
            compare_state(r, rec, f, c, i, now, &cur->st);
    }
}

/* Appends a sentence to the result's note. */
static void note(cs_replay_result *r, const char *text)
{
    size_t n = strlen(r->note);
    snprintf(r->note + n, sizeof r->note - n, "%s%s", n ? "; " : "", text);
}

/* A file named by the log failed to load: say that the log named it. */
static int from_log(sh_err *err, const char *log, const char *what)
{
    sh_err inner = *err;
    return sh_err_set(err, log, 0, "the run's %s, as RUN_INFO records it: %s", what, inner.msg);
}

/* A text recorded in RUN_INFO must be the one its hash names. */
static int check_text(const char *log, const char *what, const char *text, const char *sha256,
                      sh_err *err)
{
    char hex[CS_SHA256_HEX];
    cs_sha256_bytes(text, strlen(text), hex);
    if (strcmp(hex, sha256) != 0)
        return sh_err_set(err, log, 0, "RUN_INFO's %s text does not match its sha256: the log is "
                          "corrupt " CS_LOG_FIX, what);
    return 0;
}

/* The FMU RUN_INFO names (relative to the top of a checkout): in the
 * checkout that holds the log, else in the working directory's, else in
 * the one of this sim_host binary, else relative to the working directory.
 * 0 and its path in out, or -1. */
static int find_fmu(const char *log, const char *recorded, char *out, size_t n)
{
    const char *from[] = {log, ".", "/proc/self/exe"};
    char root[4096];
    for (int i = 0; i < 3; i++)
        if (recorded[0] != '/' && cs_path_root(from[i], root, sizeof root) == 0 &&
            snprintf(out, n, "%s/%s", root, recorded) < (int)n && access(out, R_OK) == 0)
            return 0;
    snprintf(out, n, "%s", recorded);
    return access(out, R_OK) == 0 ? 0 : -1;
}

/* The FMU: --fmu's (its hash compared and the difference noted), or the
 * run's own, found from its recorded path and refused unless its sha256 is
 * the log's. */
static int open_fmu(const cs_replay_opts *o, const gaitlearn_run_info_t *info, fi_fmu **fmu,
                    cs_replay_result *r, sh_err *err)
{
    char path[4096], sha[CS_SHA256_HEX];
    if (!o->fmu && find_fmu(o->log, info->fmu, path, sizeof path))
        return sh_err_set(err, o->log, 0, "the run's FMU %s (the path RUN_INFO records, relative "
                          "to the top of the checkout) is not in the checkout that holds the log, "
                          "the working directory's or sim_host's (fix: pass --fmu FILE.fmu; its "
                          "sha256 is checked against the log's)", info->fmu);
    const char *use = o->fmu ? o->fmu : path;
    if (cs_sha256_file(use, sha, err) || !(*fmu = fi_fmu_open(use, err)))
        return o->fmu ? -1 : from_log(err, o->log, "FMU");
    bool same = strcmp(sha, info->fmu_sha256) == 0;
    if (!o->fmu && !same)
        return sh_err_set(err, use, 0, "sha256 %.12s... differs from the log's %.12s...: this is not "
                          "the FMU the run used (its path comes from the log) (fix: rebuild it from the "
                          "run's sources, or pass --fmu FILE.fmu to replay against another build "
                          "on purpose)", sha, info->fmu_sha256);
    if (!same)
        snprintf(r->note, sizeof r->note, "%.400s is not the run's FMU (sha256 %.12s..., the log's "
                 "%.12s...): replaying against another build", use, sha, info->fmu_sha256);
    snprintf(r->sources, sizeof r->sources, "robot %.300s and experiment %.300s %s; FMU %.300s%s",
             info->robot, o->experiment ? o->experiment : info->experiment,
             o->experiment ? "(--experiment; the robot from the log's text)"
                           : "from the log's texts (--experiment overrides)",
             use, o->fmu ? " (--fmu)" : " (the log's path, sha256 checked; --fmu overrides)");
    return 0;
}

static int apply_sets(const cs_replay_opts *o, cs_experiment *e, sh_err *err)
{
    for (int k = 0; k < o->n_set; k++) {
        int i = 0;
        while (i < e->n_params && strcmp(e->params[i].name, o->set[k].name) != 0)
            i++;
        if (i == e->n_params && e->n_params++ == CS_MAX_PARAMS)
            return sh_err_set(err, o->log, 0, "too many controller parameters");
        e->params[i] = o->set[k];
    }
    return 0;
}

static int setup_controllers(const cs_replay_opts *o, const recording *rec, cs_experiment *e,
                             rb_model **model, fi_fmu **fmu, cs_controller **ctl,
                             cs_replay_result *r, sh_err *err)
{
    const gaitlearn_run_info_t *info = &rec->info;
    if (check_text(o->log, "robot", info->robot_text, info->robot_sha256, err) ||
        check_text(o->log, "experiment", info->experiment_text, info->experiment_sha256, err))
        return -1;
    if (o->experiment ? cs_experiment_load(o->experiment, e, err)
                      : cs_experiment_load_text(info->experiment, info->experiment_text, e, err))
        return o->experiment ? -1 : from_log(err, o->log, "experiment");
    e->period = info->period_s;
    e->comm_step = info->comm_step_s;
    if (apply_sets(o, e, err))
        return -1;
    if (rb_model_load_text(info->robot, info->robot_text, model, err))
        return from_log(err, o->log, "robot");
    if ((*model)->n_mod != info->n_modules)
        return sh_err_set(err, o->log, 0, "the robot RUN_INFO records has %d modules; the log "
                          "has %d: the log is corrupt " CS_LOG_FIX, (*model)->n_mod,
                          info->n_modules);
    if (open_fmu(o, info, fmu, r, err))
        return -1;
    return cs_controllers_open(ctl, *fmu, *model, e, (uint64_t)info->seed, err);
}

int cs_replay(const cs_replay_opts *o, cs_replay_result *r, sh_err *err)
{
    *r = (cs_replay_result){.module = -1};
    recording rec = {0};
    cs_experiment e;
    rb_model *model = NULL;
    fi_fmu *fmu = NULL;
    cs_controller *ctl = NULL;
    int rc = read_log(o->log, &rec, err);
    if (rc == 0)
        rc = setup_controllers(o, &rec, &e, &model, &fmu, &ctl, r, err);
    if (rc == 0) {
        int n = rec.info.n_modules;
        double h = rec.info.comm_step_s;
        int64_t h_us = llround(h * 1e6);
        cursors cur = {0};
        for (int64_t s = 0; s * h_us < rec.end && !r->diverged; s++, r->steps++)
            replay_step(r, &rec, fmu, ctl, n, s * h_us, (double)s * h, h, &cur);
        if (!r->diverged && cur.st < rec.st.n)
            diverge(r, &rec, rec.st.v[cur.st].t, rec.st.v[cur.st].module, "iteration",
                    "the log has a learner state the replay never reached");
        else if (!r->diverged && cur.out < rec.out.n)
            diverge(r, &rec, rec.out.v[cur.out].t, rec.out.v[cur.out].module, "msg_out",
                    "the log has a message the replay never sent");
        else if (!r->diverged && cur.cm < rec.cm.n)
            diverge(r, &rec, rec.cm.v[cur.cm].t, 0, "command",
                    "the log has actuator commands the replay never reached");
        else if (!r->diverged && cur.jt < rec.jt.n)
            diverge(r, &rec, rec.jt.v[cur.jt].t, 0, "angle",
                    "the log has joint angles the replay never fed");
        if (!r->diverged && rec.cm.n == 0)
            note(r, "the log holds no actuator commands (written by a sim_host from before "
                 "they were logged): only messages and learner states compared");
    }
    cs_controllers_close(ctl, rec.info.n_modules);
    fi_fmu_close(fmu);
    rb_model_free(model);
    free_recording(&rec);
    return rc;
}
