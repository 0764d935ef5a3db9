/* cs_run: the co-simulation loop of one trial. */
#include "cosim/cs_run.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "common/sh_version.h"
#include "cosim/cs_bus.h"
#include "cosim/cs_conflicts.h"
#include "cosim/cs_controller.h"
#include "cosim/cs_falls.h"
#include "cosim/cs_geometry.h"
#include "cosim/cs_path.h"
#include "cosim/cs_record.h"
#include "cosim/cs_watchdog.h"
#include "fmu/fi_fmu.h"
#include "gaitlearn_event_t.h"
#include "physics/ph_profile.h"
#include "physics/ph_world.h"
#include "reconf/rc_exec.h"
#include "robot/rb_model.h"

/* Mutable data of a run; the model, profile, FMU and experiment are the
 * immutable inputs it is built from. */
typedef struct {
    const cs_experiment *exp;
    rb_model *model;
    const ph_profile *profile;
    fi_fmu *fmu;
    ph_world *world;
    int glitches_before;        /* of the worlds a reconfiguration replaced */
    cs_bus *bus;
    cs_controller *ctl;
    int n;
    int *faulted;          /* the experiment holds this module still */
    double *fault_angle;
    double *velocity;      /* per completed iteration, m/s */
    float *angles;
    double (*pose_pos)[3], (*pose_quat)[4], *pose_joint; /* POSES buffers */
    int8_t *n_parts, *n_joints;
    rb_model *targets[CS_MAX_EVENTS]; /* reconfigure events: the robot each becomes */
    rc_sequence *seqs[CS_MAX_EVENTS];  /* sequence events: the motion each carries out */
    rc_exec reconf;                    /* the sequence running, if any */
    int (*latch)[CS_MAX_CONNECTORS];   /* peer module*8+connector of each male end, or -1 */
    int n_reconf;                      /* sequences started, and how each ended */
    struct { int iteration; rc_status end; double duration_s; } reconfs[CS_MAX_EVENTS];
    double com_prev[3];
    int64_t h_us;
    int64_t now_us;        /* the end of the last communication step */
    cs_falls falls;
    int substeps;
    char log_path[CS_PATH_MAX + 32], summary_path[CS_PATH_MAX + 32]; /* out_dir + a file name */
    int lock_fd;                /* the output folder, flock()ed; valid when locked */
    bool locked;
    cs_file_record robot_rec, exp_rec;  /* what the log records of the inputs */
    char fmu_rec[4096], fmu_sha256[CS_SHA256_HEX];
} run;

const char *cs_outcome_name(cs_outcome o)
{
    static const char *const names[] = {"completed", "fell", "physics_failure", "interrupted"};
    return names[o];
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- setting up ---------------------------------------------------------- */

static int open_controllers(run *r, uint64_t seed, sh_err *err)
{
    r->ctl = calloc((size_t)r->n, sizeof *r->ctl);
    if (!r->ctl)
        return sh_err_set(err, "sim_host", 0, "out of memory");
    for (int i = 0; i < r->n; i++) {
        const rb_module *m = &r->model->mod[i];
        const mt_type *t = mt_get(m->type);
        cs_controller_setup s = {i, seed, t->n_conn, t->n_joint, m->pose, r->exp,
                                 t->name, r->model->file, m->line};
        if (cs_controller_open(&r->ctl[i], r->fmu, m->name, &s, err))
            return -1; /* the message names the file at fault; modules share parameters */
    }
    return 0;
}

static const ph_profile *profile_for(const cs_experiment *e, const rb_model *m, sh_err *err)
{
    if (!e->profile[0])
        return ph_profile_default(m->mod[0].type);
    const ph_profile *p = ph_profile_find(e->profile);
    mt_id type = m->mod[0].type;
    if (!p)
        sh_err_set(err, e->file, e->profile_line, "unknown physics profile \"%s\" (fix: use one "
                   "of %s)", e->profile, ph_profile_names());
    else if (!ph_profile_fits(p, type)) {
        sh_err_set(err, e->file, e->profile_line, "physics profile %s is made for %s robots, but "
                   "%s is made of %s modules (fix: use a profile for them, e.g. %s, or leave "
                   "profile out)", p->name, p->mtran ? "M-TRAN" : "ATRON", m->name,
                   mt_get(type)->name, ph_profile_default(type)->name);
        return NULL;
    }
    return p;
}

/* mkdir -p: creates the folder and any missing parents. */
static int make_dirs(const char *path)
{
    char p[CS_PATH_MAX + 1];
    if (snprintf(p, sizeof p, "%s", path) >= (int)sizeof p)
        return -1;
    for (char *c = p + 1; *c; c++) {
        if (*c != '/')
            continue;
        *c = 0;
        if (mkdir(p, 0777) != 0 && access(p, F_OK) != 0)
            return -1;
        *c = '/';
    }
    if (mkdir(p, 0777) != 0 && access(p, W_OK) != 0)
        return -1;
    return 0;
}

/* A reconfiguration keeps every module and its controller: the target
 * robot must have the same modules, by name and type, in the same order. */
static int load_target(run *r, int k, sh_err *err)
{
    const cs_event *ev = &r->exp->events[k];
    rb_model *t;
    if (rb_model_load(ev->robot, &t, err))
        return cs_experiment_blame(r->exp, ev->line, ev->robot, "the robot file it names", err);
    r->targets[k] = t;
    bool same = t->n_mod == r->model->n_mod;
    for (int i = 0; same && i < t->n_mod; i++)
        same = strcmp(t->mod[i].name, r->model->mod[i].name) == 0 &&
               t->mod[i].type == r->model->mod[i].type;
    if (!same)
        return sh_err_set(err, r->exp->file, ev->line, "%s is not a reconfiguration of %s: the "
                          "modules (names, types, order) differ (fix: list the same modules)",
                          ev->robot, r->exp->robot);
    return 0;
}

/* A sequence is read against the robot it starts from, so a wrong module
 * or connector fails before the run with the sequence file's line. */
static int load_sequence(run *r, int k, sh_err *err)
{
    const cs_event *ev = &r->exp->events[k];
    if (access(ev->sequence, R_OK) != 0)
        return sh_err_set(err, r->exp->file, ev->line, "cannot read the sequence file %s (fix: "
                          "check the path; sequences are in robots/sequences/)", ev->sequence);
    if (!(r->seqs[k] = malloc(sizeof *r->seqs[k])))
        return sh_err_set(err, "sim_host", 0, "out of memory");
    return rc_sequence_load(ev->sequence, r->model, r->seqs[k], err);
}

/* Events apply at the boundary that starts their iteration, 1 to N (N:
 * once the last iteration is over); at 0 or after N one would silently
 * never apply.  Checked here, where N includes --iterations/--duration. */
static int check_event_iteration(const cs_experiment *e, const cs_event *ev, sh_err *err)
{
    if (ev->iteration >= 1 && ev->iteration <= e->iterations)
        return 0;
    return sh_err_set(err, e->file, ev->line, "event at iteration %d is never applied: the run has "
                      "iterations 1 to %d, and an event applies at the start of its iteration "
                      "(fix: use an iteration from 1 to %d, or run more iterations)",
                      ev->iteration, e->iterations, e->iterations);
}

/* The reward is the distance of one period divided by the period: the
 * period must hold a whole number of communication steps, or a boundary
 * falls between steps and the distance is of a different time. */
static int check_period(const cs_experiment *e, sh_err *err)
{
    double steps = e->period / e->comm_step;
    if (steps >= 1 - 1e-9 && fabs(steps - round(steps)) <= 1e-6 * steps)
        return 0;
    return sh_err_set(err, e->file, e->period_line, "period %g s is not a whole number of "
                      "communication steps of %g s (fix: a multiple of comm_step, e.g. %g)",
                      e->period, e->comm_step, e->comm_step * fmax(1, round(steps)));
}

/* Events name modules and connectors of the robot: check them before the
 * run, so a typo fails at once with its line, not hours later. */
static int check_events(run *r, sh_err *err)
{
    const cs_experiment *e = r->exp;
    for (int k = 0; k < e->n_events; k++) {
        const cs_event *ev = &e->events[k];
        if (check_event_iteration(e, ev, err))
            return -1;
        if (ev->kind == CS_EV_RECONFIGURE || ev->kind == CS_EV_SEQUENCE) {
            if (ev->kind == CS_EV_RECONFIGURE ? load_target(r, k, err) : load_sequence(r, k, err))
                return -1;
            continue;
        }
        if (ev->kind == CS_EV_LINKS)
            continue;
        int m = rb_model_find(r->model, ev->module);
        if (m < 0)
            return sh_err_set(err, e->file, ev->line, "no module named %s in %s (fix: use a module "
                              "name of the robot file)", ev->module, e->robot);
        const mt_type *t = mt_get(r->model->mod[m].type);
        bool conn_event = ev->kind == CS_EV_CONNECT || ev->kind == CS_EV_DISCONNECT;
        if (conn_event && (ev->connector >= t->n_conn || !t->conn[ev->connector].male)) {
            char males[64] = "";
            for (int c = 0, n = 0; c < t->n_conn; c++)
                if (t->conn[c].male)
                    n += snprintf(males + n, sizeof males - (size_t)n, "%s%d", n ? ", " : "", c);
            return sh_err_set(err, e->file, ev->line, "%s.%d is not a male connector of module type %s "
                              "(fix: connect and disconnect act from the male side: %s)", ev->module,
                              ev->connector, t->name, males);
        }
    }
    return cs_conflicts_check(e, r->model, r->seqs, err);
}

/* One run at a time per folder: two runs into one --out would interleave
 * their files (one's summary beside the other's log).  The lock goes with
 * the process, however it ends. */
static int lock_folder(run *r, const char *dir, sh_err *err)
{
    r->lock_fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (r->lock_fd < 0)
        return sh_err_set(err, dir, 0, "cannot open the output folder: %s (fix: choose a "
                          "readable --out)", strerror(errno));
    r->locked = true;
    if (flock(r->lock_fd, LOCK_EX | LOCK_NB) != 0)
        return sh_err_set(err, dir, 0, "another sim_host is running into this folder (fix: wait "
                          "for it to end, or choose another --out)");
    return 0;
}

/* An earlier run's results in the output folder are kept unless the user
 * asked to replace them: a second run must not silently lose the first. */
static int earlier_results(const run *r, const cs_opts *o, sh_err *err)
{
    char part[CS_PATH_MAX + 64];
    snprintf(part, sizeof part, "%s.part", r->log_path);
    const char *found = access(r->summary_path, F_OK) == 0 ? "summary.json"
                        : access(r->log_path, F_OK) == 0 ? "run.lcmlog"
                        : access(part, F_OK) == 0        ? "run.lcmlog.part" : NULL;
    if (!found || o->overwrite)
        return 0;
    return sh_err_set(err, o->out_dir, 0, "holds %s of an earlier run (fix: choose another "
                      "--out, or pass --overwrite to replace it)", found);
}

/* The log describes the run by itself: the robot and experiment files'
 * texts and hashes, the FMU's hash, each path as cs_path_record names it. */
static int record_inputs(run *r, sh_err *err)
{
    const cs_experiment *e = r->exp;
    cs_path_record(e->fmu, r->fmu_rec, sizeof r->fmu_rec);
    return cs_record_file(e->robot, &r->robot_rec, err) || cs_record_file(e->file, &r->exp_rec, err) ||
                   cs_sha256_file(e->fmu, r->fmu_sha256, err)
               ? -1
               : 0;
}

static void log_run_info(run *r, uint64_t seed)
{
    const cs_experiment *e = r->exp;
    char *names[RB_MAX_MODULES];
    for (int i = 0; i < r->n; i++)
        names[i] = r->model->mod[i].name;
    gaitlearn_run_info_t m = {
        .robot = r->robot_rec.path, .fmu = r->fmu_rec, .guid = (char *)fi_fmu_guid(r->fmu),
        .experiment = r->exp_rec.path, .seed = (int64_t)seed, .period_s = e->period,
        .comm_step_s = e->comm_step, .iterations = e->iterations, .n_modules = r->n,
        .module_names = names, .fmu_sha256 = r->fmu_sha256, .profile = (char *)r->profile->name,
        .sim_host = (char *)sh_version(), .poses_every_s = e->poses_every,
        .robot_sha256 = r->robot_rec.sha256, .robot_text = r->robot_rec.text,
        .experiment_sha256 = r->exp_rec.sha256, .experiment_text = r->exp_rec.text,
    };
    cs_bus_run_info(r->bus, &m);
}

/* A string the summary cannot hold (jansson takes UTF-8 only) is refused
 * before the run, not after it. */
static int summary_strings_ok(const run *r, sh_err *err)
{
    const char *s[] = {r->exp->robot, r->exp->fmu, r->exp->file, fi_fmu_guid(r->fmu)};
    const char *what[] = {"the robot path", "the FMU path", "the experiment path", "the FMU's GUID"};
    for (int i = 0; i < 4; i++) {
        json_t *j = json_string(s[i]);
        if (!j)
            return sh_err_set(err, r->exp->file, 0, "%s is not valid UTF-8, so summary.json "
                              "cannot hold it (fix: rename the file, or correct the FMU)", what[i]);
        json_decref(j);
    }
    return 0;
}

static int setup(run *r, const cs_opts *o, sh_err *err)
{
    const cs_experiment *e = r->exp = o->exp;
    /* Every file name below is the folder plus a short name: a bounded
     * folder means no path is ever cut short. */
    if (strlen(o->out_dir) > CS_PATH_MAX)
        return sh_err_set(err, "--out", 0, "the folder's path has %zu characters, more than %d "
                          "(fix: give a shorter --out)", strlen(o->out_dir), CS_PATH_MAX);
    if (rb_model_load(e->robot, &r->model, err))
        return cs_experiment_blame(e, e->robot_line, e->robot, "the robot file it names", err);
    r->n = r->model->n_mod;
    if (check_events(r, err) || !(r->profile = profile_for(e, r->model, err)))
        return -1;
    cs_falls_init(&r->falls, r->model);
    double steps = e->comm_step / r->profile->dt;
    r->substeps = (int)lround(steps);
    if (r->substeps < 1 || fabs(steps - r->substeps) > 1e-6)
        return sh_err_set(err, e->file, e->comm_step_line, "comm_step %g s is not a whole number of "
                          "physics steps of %g s (profile %s) (fix: a multiple of %g s, e.g. 0.05)",
                          e->comm_step, r->profile->dt, r->profile->name, r->profile->dt);
    if (check_period(e, err))
        return -1;
    r->h_us = llround(e->comm_step * 1e6);
    cs_watchdog_enter("loading the binary (dlopen)", NULL, -1);
    r->fmu = fi_fmu_open(e->fmu, err);
    cs_watchdog_leave();
    if (!r->fmu)
        return cs_experiment_blame(e, e->fmu_line, e->fmu, "the FMU it names", err);
    if (summary_strings_ok(r, err) || record_inputs(r, err))
        return -1;
    r->faulted = calloc((size_t)r->n, sizeof *r->faulted);
    r->fault_angle = calloc((size_t)r->n, sizeof *r->fault_angle);
    r->velocity = calloc((size_t)e->iterations + 1, sizeof *r->velocity);
    r->angles = calloc((size_t)r->n, sizeof *r->angles);
    r->pose_pos = calloc((size_t)r->n * MT_MAX_PARTS, sizeof *r->pose_pos);
    r->pose_quat = calloc((size_t)r->n * MT_MAX_PARTS, sizeof *r->pose_quat);
    r->pose_joint = calloc((size_t)r->n * MT_MAX_JOINTS, sizeof *r->pose_joint);
    r->latch = calloc((size_t)r->n, sizeof *r->latch);
    r->n_parts = calloc((size_t)r->n, 1);
    r->n_joints = calloc((size_t)r->n, 1);
    if (!r->faulted || !r->fault_angle || !r->velocity || !r->angles || !r->pose_pos || !r->latch ||
        !r->pose_quat || !r->pose_joint || !r->n_parts || !r->n_joints)
        return sh_err_set(err, "sim_host", 0, "out of memory");
    if (make_dirs(o->out_dir) != 0)
        return sh_err_set(err, o->out_dir, 0, "cannot create the output folder (fix: choose a "
                          "writable --out)");
    snprintf(r->log_path, sizeof r->log_path, "%s/run.lcmlog", o->out_dir);
    snprintf(r->summary_path, sizeof r->summary_path, "%s/summary.json", o->out_dir);
    if (lock_folder(r, o->out_dir, err) || earlier_results(r, o, err))
        return -1;
    /* Stale results of an earlier run must not pass for this one's. */
    unlink(r->log_path);
    unlink(r->summary_path);
    if (!(r->world = ph_world_create(r->model, r->profile, err)))
        return -1;
    if (!(r->bus = cs_bus_create(r->n, &e->links, o->seed, r->log_path, err)))
        return -1;
    cs_watchdog_set_log(cs_bus_log_part(r->bus), cs_bus_flush_log, r->bus);
    return open_controllers(r, o->seed, err);
}

static void teardown(run *r)
{
    if (r->ctl)
        for (int i = 0; i < r->n; i++)
            if (r->ctl[i].inst)
                cs_controller_close(&r->ctl[i]);
    free(r->ctl);
    if (r->world)
        ph_world_destroy(r->world);
    fi_fmu_close(r->fmu);
    rb_model_free(r->model);
    cs_record_free(&r->robot_rec);
    cs_record_free(&r->exp_rec);
    for (int k = 0; k < CS_MAX_EVENTS; k++) {
        rb_model_free(r->targets[k]);
        free(r->seqs[k]);
    }
    free(r->faulted);
    free(r->fault_angle);
    free(r->velocity);
    free(r->angles);
    free(r->pose_pos);
    free(r->pose_quat);
    free(r->pose_joint);
    free(r->latch);
    free(r->n_parts);
    free(r->n_joints);
    if (r->locked)
        close(r->lock_fd); /* releases the folder's lock */
}

/* ---- one communication step ------------------------------------------------ */

/* `what` failed; a failed call adds the FMU's own message. */
static void fail_module(run *r, int i, int64_t now, const char *what, bool call)
{
    char detail[700];
    const char *said = call ? fi_inst_last_message(r->ctl[i].inst) : ""; /* the FMU's last log line */
    snprintf(detail, sizeof detail, "%s%s%s", what, *said ? ": " : "", said);
    r->ctl[i].failed = true;
    for (int k = 0; k < mt_get(r->model->mod[i].type)->n_joint; k++)
        ph_world_set_command(r->world, i, k, PH_MODE_VELOCITY, 0);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_FMU_FAILURE, i, detail);
}

static void feed_inputs(run *r, int64_t now)
{
    int32_t msgs[CS_MAX_CONNECTORS];
    bool any_angle = false;
    for (int i = 0; i < r->n; i++) {
        cs_controller *c = &r->ctl[i];
        for (int k = 0; k < CS_MAX_CONNECTORS; k++)
            msgs[k] = cs_bus_take_message(r->bus, i, k);
        int32_t it;
        double reward;
        int has = cs_bus_take_reward(r->bus, i, &it, &reward);
        bool any_msg = false;
        for (int k = 0; k < CS_MAX_CONNECTORS; k++)
            any_msg |= msgs[k] != 0;
        if (has || any_msg)
            cs_bus_input(r->bus, now, i, has, has ? it : 0, has ? reward : 0, msgs);
        double angle = ph_world_joint_angle(r->world, i, 0);
        r->angles[i] = (float)angle;
        any_angle |= c->reads_angle;
        if (!c->failed && cs_controller_inputs(c, has ? &it : NULL, &reward, (double)r->angles[i],
                                               msgs) > fmi2Warning)
            fail_module(r, i, now, "setting inputs", true);
    }
    /* Replay feeds exactly these (float) angles back. */
    if (any_angle)
        cs_bus_joints(r->bus, now, r->n, r->angles);
}

static void take_outputs(run *r, int i, int64_t now)
{
    cs_controller *c = &r->ctl[i];
    fmi2Integer mode[CS_MAX_JOINTS], out[CS_MAX_CONNECTORS];
    fmi2Real cmd[CS_MAX_JOINTS];
    int32_t before = c->iteration;
    if (cs_controller_outputs(c, mode, cmd, out) > fmi2Warning)
        return fail_module(r, i, now, "reading outputs", true);
    for (int k = 0; k < c->n_act; k++) {
        if (!isfinite(cmd[k]))
            return fail_module(r, i, now, "non-finite actuator command", false);
        if (!r->faulted[i] && !rc_exec_drives(&r->reconf, i))
            ph_world_set_command(r->world, i, k, mode[k] ? PH_MODE_POSITION : PH_MODE_VELOCITY,
                                 cmd[k]);
    }
    for (int k = 0; k < c->n_conn; k++) {
        if (!out[k])
            continue;
        int peer = -1, peer_con = -1;
        ph_world_attached(r->world, i, k, &peer, &peer_con);
        cs_bus_send(r->bus, now, r->h_us, i, k, peer, peer_con, out[k]);
    }
    if (c->iteration != before) {
        int16_t choices[CS_MAX_CHOICES];
        double q[CS_MAX_Q];
        if (cs_controller_state(c, choices, q) > fmi2Warning)
            return fail_module(r, i, now, "reading the learner state", true);
        for (int k = 0; k < c->n_q; k++)
            if (!isfinite(q[k]))
                return fail_module(r, i, now, "non-finite learner state", false);
        cs_bus_learner(r->bus, now, i, c->iteration, c->n_choice, choices, c->n_q, q);
    }
}

/* fmi2Discard (the step was not done) fails the module like an error: the
 * host cannot retry a controller's step with a shorter one.  A value that
 * is no fmi2Status at all is named as such. */
static const char *step_failure(fmi2Status st, char *buf, size_t n)
{
    switch (st) {
    case fmi2Discard: return "fmi2DoStep returned fmi2Discard";
    case fmi2Error: return "fmi2DoStep returned fmi2Error";
    case fmi2Fatal: return "fmi2DoStep returned fmi2Fatal";
    case fmi2Pending: return "fmi2DoStep returned fmi2Pending";
    default:
        snprintf(buf, n, "fmi2DoStep returned %d, which is not an fmi2Status", (int)st);
        return buf;
    }
}

static void step_controllers(run *r, int64_t now, double t, double h)
{
    feed_inputs(r, now);
    for (int i = 0; i < r->n; i++) {
        if (r->ctl[i].failed)
            continue;
        fmi2Status st = cs_controller_step(&r->ctl[i], t, h);
        char why[64];
        if (st != fmi2OK && st != fmi2Warning)
            fail_module(r, i, now, step_failure(st, why, sizeof why), true);
        else
            take_outputs(r, i, now);
    }
}

/* ---- iteration boundaries ------------------------------------------------- */

static double reward_of(const run *r, const double com[3])
{
    double d[3] = {com[0] - r->com_prev[0], com[1] - r->com_prev[1], com[2] - r->com_prev[2]};
    if (r->exp->horizontal_reward)
        d[1] = 0; /* y is up: bobbing is not travelling */
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / r->exp->period;
}

/* Self-reconfiguration without the motion: the world is rebuilt as the
 * target robot at the same place (its centre of mass moved onto the old
 * one's in the ground plane), every module keeps its controller, and the
 * jump is not counted as travel.  (The published motion script forms no
 * new connections in this simulator: sim_host/README.md.) */
static int reconfigure(run *r, int k, int64_t now, sh_err *err)
{
    const rb_model *t = r->targets[k];
    rb_model *placed = malloc(sizeof *placed);
    if (!placed)
        return sh_err_set(err, "sim_host", 0, "out of memory");
    memcpy(placed, t, sizeof *placed);
    double old[3], com[3];
    ph_world_com(r->world, old);
    ph_world *probe = ph_world_create(t, r->profile, err);
    if (!probe) {
        free(placed);
        return -1;
    }
    ph_world_com(probe, com);
    ph_world_destroy(probe);
    for (int i = 0; i < placed->n_mod; i++) {
        placed->mod[i].pos[0] += old[0] - com[0];
        placed->mod[i].pos[2] += old[2] - com[2];
    }
    ph_world *w = ph_world_create(placed, r->profile, err);
    if (!w) {
        free(placed);
        return -1;
    }
    r->glitches_before += ph_world_glitches(r->world);
    ph_world_destroy(r->world);
    r->world = w;
    rb_model_free(r->model);
    r->model = placed;
    for (int i = 0; i < r->n; i++)
        if (r->faulted[i])
            ph_world_set_command(r->world, i, 0, PH_MODE_POSITION, r->fault_angle[i]);
    ph_world_com(r->world, r->com_prev);
    char target[512];
    cs_path_record(r->exp->events[k].robot, target, sizeof target);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_RECONFIGURATION, -1, target);
    return 0;
}

/* ---- self-reconfiguration as motion -------------------------------------- */

/* The modules the sequence drives do not learn while it runs: their rewards
 * are withheld (their learners keep their estimates, controller_fmu/README.md). */
static void withhold_driven(run *r)
{
    for (int i = 0; i < r->n; i++)
        cs_bus_withhold_reward(r->bus, i, rc_exec_drives(&r->reconf, i));
}

/* The latches that closed or opened since the last call go to the log
 * (log = false: only take the snapshot). */
static void log_latches(run *r, int64_t now, bool log)
{
    for (int i = 0; i < r->n; i++) {
        const mt_type *t = mt_get(r->model->mod[i].type);
        for (int c = 0; c < t->n_conn && c < CS_MAX_CONNECTORS; c++) {
            int pm = -1, pc = 0;
            if (!t->conn[c].male)
                continue;
            int now_peer = ph_world_attached(r->world, i, c, &pm, &pc)
                               ? pm * CS_MAX_CONNECTORS + pc : -1;
            int was = r->latch[i][c];
            r->latch[i][c] = now_peer;
            if (!log || was == now_peer)
                continue;
            int peer = now_peer >= 0 ? now_peer : was;
            char detail[160];
            snprintf(detail, sizeof detail, "%s.%d %s %s.%d", r->model->mod[i].name, c,
                     now_peer >= 0 ? "latched to" : "released from",
                     r->model->mod[peer / CS_MAX_CONNECTORS].name, peer % CS_MAX_CONNECTORS);
            cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_LATCH, i, detail);
        }
    }
}

static void start_sequence(run *r, int k, int64_t now)
{
    if (rc_exec_active(&r->reconf)) {
        cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_RECONF_FAILED, -1, "a sequence is still "
                     "running; this one is skipped");
        return;
    }
    rc_exec_start(&r->reconf, r->seqs[k], r->world);
    log_latches(r, now, false);
    r->reconfs[r->n_reconf].iteration = r->exp->events[k].iteration;
    r->reconfs[r->n_reconf++].end = RC_RUNNING;
    withhold_driven(r);
    char seq[512]; /* as logs name files: relative to the checkout, never absolute */
    cs_path_record(r->exp->events[k].sequence, seq, sizeof seq);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_RECONF_START, -1, seq);
}

/* After each communication step: the sequence's progress goes to the log;
 * when it ends (done or failed) its modules return to their controllers. A
 * failed sequence is logged and the run goes on: only the physics can fail
 * a run. */
static void tick_sequence(run *r, int64_t now)
{
    if (!rc_exec_active(&r->reconf))
        return;
    rc_status st = rc_exec_tick(&r->reconf, r->world);
    log_latches(r, now, true);
    static const int kinds[] = {0, GAITLEARN_EVENT_T_RECONF_STEP, GAITLEARN_EVENT_T_RECONF_DONE,
                                GAITLEARN_EVENT_T_RECONF_FAILED};
    if (st != RC_RUNNING)
        cs_bus_event(r->bus, now, kinds[st], -1, r->reconf.msg);
    if (st == RC_DONE || st == RC_FAILED) {
        withhold_driven(r);
        r->reconfs[r->n_reconf - 1].end = st;
        /* to the millisecond: the elapsed time sums 0.05 s steps */
        r->reconfs[r->n_reconf - 1].duration_s =
            round(rc_exec_elapsed(&r->reconf, r->world) * 1e3) / 1e3;
    }
}

/* A reward taken while a sequence runs is marked in the log. */
static void mark_reward(run *r, int64_t now, int iteration)
{
    if (!rc_exec_active(&r->reconf))
        return;
    char detail[64];
    snprintf(detail, sizeof detail, "iteration %d", iteration);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_RECONF_REWARD, -1, detail);
}

static int apply_events(run *r, int iteration, int64_t now, sh_err *err)
{
    for (int k = 0; k < r->exp->n_events; k++) {
        const cs_event *ev = &r->exp->events[k];
        if (ev->iteration != iteration)
            continue;
        if (ev->kind == CS_EV_RECONFIGURE) {
            if (reconfigure(r, k, now, err))
                return -1;
            continue;
        }
        if (ev->kind == CS_EV_SEQUENCE) {
            start_sequence(r, k, now);
            continue;
        }
        int m = ev->kind == CS_EV_LINKS ? -1 : rb_model_find(r->model, ev->module);
        char detail[900];
        if (ev->kind == CS_EV_LINKS) {
            cs_bus_set_links(r->bus, &ev->links);
            snprintf(detail, sizeof detail, "loss %g delay_steps %d baud %g reward_loss %g",
                     ev->links.loss, ev->links.delay_steps, ev->links.baud, ev->links.reward_loss);
            cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_LINK_FAULTS, -1, detail);
        } else if (ev->kind == CS_EV_FAULT) {
            r->faulted[m] = 1;
            r->fault_angle[m] = ev->angle;
            ph_world_set_command(r->world, m, 0, PH_MODE_POSITION, ev->angle);
            snprintf(detail, sizeof detail, "stopped at %.1f deg", ev->angle * 57.29577951308232);
            cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_FAULT, m, detail);
        } else if (ev->kind == CS_EV_REACTIVATE) {
            r->faulted[m] = 0;
            cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_REACTIVATION, m, "reactivated");
        } else {
            bool on = ev->kind == CS_EV_CONNECT;
            sh_err why = {0};
            int rc = on ? ph_world_connect(r->world, m, ev->connector, &why)
                        : ph_world_disconnect(r->world, m, ev->connector, &why);
            snprintf(detail, sizeof detail, "connector %d%s%s", ev->connector, rc ? ": refused: " : "",
                     rc ? why.msg : "");
            cs_bus_event(r->bus, now, on ? GAITLEARN_EVENT_T_CONNECT : GAITLEARN_EVENT_T_DISCONNECT,
                         m, detail);
        }
    }
    return 0;
}

static void quat_of(const double R[9], double q[4])
{
    double tr = R[0] + R[4] + R[8];
    if (tr > 0) {
        double s = sqrt(tr + 1.0) * 2;
        q[0] = 0.25 * s, q[1] = (R[7] - R[5]) / s, q[2] = (R[2] - R[6]) / s, q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        double s = sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
        q[0] = (R[7] - R[5]) / s, q[1] = 0.25 * s, q[2] = (R[1] + R[3]) / s, q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        double s = sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
        q[0] = (R[2] - R[6]) / s, q[1] = (R[1] + R[3]) / s, q[2] = 0.25 * s, q[3] = (R[5] + R[7]) / s;
    } else {
        double s = sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
        q[0] = (R[3] - R[1]) / s, q[1] = (R[2] + R[6]) / s, q[2] = (R[5] + R[7]) / s, q[3] = 0.25 * s;
    }
}

static void log_poses(run *r, int64_t now)
{
    int p = 0, j = 0;
    for (int i = 0; i < r->n; i++) {
        const mt_type *t = mt_get(r->model->mod[i].type);
        r->n_parts[i] = (int8_t)t->n_part;
        r->n_joints[i] = (int8_t)t->n_joint;
        for (int k = 0; k < t->n_part; k++, p++) {
            double R[9];
            ph_world_part_pose(r->world, i, k, r->pose_pos[p], R);
            quat_of(R, r->pose_quat[p]);
        }
        for (int k = 0; k < t->n_joint; k++)
            r->pose_joint[j++] = ph_world_joint_angle(r->world, i, k);
    }
    double com[3];
    ph_world_com(r->world, com);
    cs_bus_poses(r->bus, now, com, r->n, r->n_parts, (const double(*)[3])r->pose_pos,
                 (const double(*)[4])r->pose_quat, r->n_joints, r->pose_joint);
}

/* ---- results ------------------------------------------------------------- */

static double mean(const double *v, int from, int to)
{
    double s = 0;
    for (int i = from; i < to; i++)
        s += v[i];
    return to > from ? s / (to - from) : 0;
}

/* How each reconfiguration sequence ended: done, failed, or still running
 * when the run ended. */
static json_t *reconfs_json(const run *r)
{
    static const char *const ends[] = {"running", "running", "done", "failed"};
    json_t *a = json_array();
    for (int i = 0; a && i < r->n_reconf; i++) {
        /* one still running when the run ended: the time it had */
        double s = r->reconfs[i].end == RC_RUNNING
                       ? round(rc_exec_elapsed(&r->reconf, r->world) * 1e3) / 1e3
                       : r->reconfs[i].duration_s;
        if (json_array_append_new(a, json_pack("{s:i, s:s, s:f}", "iteration", r->reconfs[i].iteration,
                                               "outcome", ends[r->reconfs[i].end], "duration_s", s))) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

static const char *stop_name(cs_stop s)
{
    return s == CS_STOP_TILT ? "true" : s == CS_STOP_AUTHORS ? "authors" : "false";
}

/* summary.json through jansson, so any path or GUID is escaped. */
static json_t *summary_json(const run *r, const cs_opts *o, const cs_result *res)
{
    json_t *v = json_array();
    for (int i = 0; v && i < res->iterations; i++)
        json_array_append_new(v, json_real(r->velocity[i]));
    json_t *j = json_pack("{s:s, s:s, s:s, s:s, s:I, s:s, s:f, s:f, s:s, s:i, s:i, s:i, s:s}",
                          "robot", r->robot_rec.path, "fmu", r->fmu_rec,
                          "guid", fi_fmu_guid(r->fmu), "experiment", r->exp_rec.path,
                          "seed", (json_int_t)o->seed, "profile", r->profile->name,
                          "period_s", r->exp->period, "comm_step_s", r->exp->comm_step,
                          "outcome", cs_outcome_name(res->outcome), "iterations", res->iterations,
                          "failed_modules", res->failed_modules,
                          "physics_glitches", res->physics_glitches,
                          "stop_on_fall", stop_name(r->exp->stop_on_fall));
    if (!j || !v || cs_falls_summary(&r->falls, r->now_us, j)) {
        json_decref(j);
        json_decref(v);
        return NULL;
    }
    if (json_object_set_new(j, "reconfigurations", reconfs_json(r)) ||
        json_object_set_new(j, "velocity_mps", v)) {
        json_decref(j);
        return NULL;
    }
    return j;
}

static int write_summary(const run *r, const cs_opts *o, const cs_result *res, sh_err *err)
{
    char part[CS_PATH_MAX + 64];
    snprintf(part, sizeof part, "%s.part", r->summary_path);
    json_t *j = summary_json(r, o, res);
    FILE *f = j ? fopen(part, "w") : NULL;
    if (!f) {
        json_decref(j);
        return sh_err_set(err, r->summary_path, 0, "cannot write the summary");
    }
    bool ok = json_dumpf(j, f, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) == 0 && fputc('\n', f) != EOF;
    json_decref(j);
    ok = fflush(f) == 0 && !ferror(f) && ok;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(part, r->summary_path) != 0) {
        unlink(part);
        return sh_err_set(err, r->summary_path, 0, "the summary could not be written (disk full?)");
    }
    return 0;
}

static void progress(const run *r, double sim, int it, double wall0, bool done)
{
    double wall = wall_now() - wall0;
    double total = r->exp->iterations * r->exp->period;
    double rtf = wall > 0 ? sim / wall : 0;
    double eta = rtf > 0 ? (total - sim) / rtf : 0;
    fprintf(stderr, "\rsim %8.1f s  iteration %5d/%d  velocity %6.2f cm/s  %7.1fx real time  "
            "ETA %5.0f s%s", sim, it, r->exp->iterations, it ? 100 * r->velocity[it - 1] : 0.0,
            rtf, eta, done ? "\n" : "");
}

/* ---- the loop ------------------------------------------------------------ */

/* The trial ends; the event says why (an ODE error names ODE's message). */
static cs_outcome physics_failure(run *r, int64_t now, cs_result *res)
{
    int health = ph_world_health(r->world);
    const char *why = ph_world_error(r->world) ? ph_world_error(r->world)
                    : health & PH_HEALTH_NAN   ? "NaN in the world state"
                                               : "exploding velocity";
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_PHYSICS_FAILURE, -1, why);
    snprintf(res->detail, sizeof res->detail, "%s", why);
    return CS_OUTCOME_PHYSICS_FAILURE;
}

/* Every fall test watches every run; the experiment's stop_on_fall says
 * which, if any, ends the trial.  Only robots that can fall over (M-TRAN
 * walkers) should stop on the tilt test: an ATRON crawler's body module
 * rolls in its normal gait. */
static bool fall_ends_trial(run *r, int health, int64_t now, cs_result *res)
{
    cs_stop stop = r->exp->stop_on_fall;
    int authors = cs_falls_watch(&r->falls, r->world, health, r->bus, now, stop == CS_STOP_AUTHORS);
    if (stop == CS_STOP_TILT && cs_falls_ours(&r->falls, health)) {
        const char *what = r->falls.endless ? "the robot is upside down (our fall test for "
                                              "endless joints)" : "the robot fell over";
        cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_FALL, -1, what);
        snprintf(res->detail, sizeof res->detail, "%s", what);
        return true;
    }
    if (stop == CS_STOP_AUTHORS && authors) {
        snprintf(res->detail, sizeof res->detail, "the robot fell over (the authors' fall test)");
        return true;
    }
    return false;
}

static cs_outcome loop(run *r, const cs_opts *o, cs_result *res, sh_err *err)
{
    const cs_experiment *e = r->exp;
    double h = e->comm_step, wall0 = wall_now(), last_print = 0;
    int64_t period_us = llround(e->period * 1e6), poses_us = llround(e->poses_every * 1e6);
    int64_t next_boundary = period_us, next_pose = 0;
    int it = 0;
    /* The robot settles onto the ground holding its pose before time 0. */
    int settled = ph_world_step(r->world, (int)lround(r->model->settle / r->profile->dt));
    ph_world_com(r->world, r->com_prev);
    log_run_info(r, o->seed);
    if (cs_geometry_log(r->bus, r->model, err))
        return CS_OUTCOME_INTERRUPTED;
    cs_bus_event(r->bus, 0, GAITLEARN_EVENT_T_START, -1, r->robot_rec.path);
    if (settled != 0)
        return physics_failure(r, 0, res);
    for (int64_t s = 0; it < e->iterations; s++) {
        int64_t now = s * r->h_us, next = (s + 1) * r->h_us;
        if (o->interrupt && *o->interrupt)
            return CS_OUTCOME_INTERRUPTED;
        if (poses_us > 0 && now >= next_pose) {
            log_poses(r, now);
            next_pose += poses_us;
        }
        step_controllers(r, now, (double)s * h, h);
        double t0 = wall_now();
        ph_world_step(r->world, r->substeps);
        res->physics_wall_s += wall_now() - t0;
        int health = ph_world_health(r->world);
        if (health & PH_HEALTH_FAILED)
            return physics_failure(r, next, res);
        tick_sequence(r, next);
        r->now_us = next;
        if (fall_ends_trial(r, health, next, res))
            return CS_OUTCOME_FELL;
        if (next >= next_boundary) {
            double com[3];
            ph_world_com(r->world, com);
            r->velocity[it] = reward_of(r, com);
            mark_reward(r, next, it);
            cs_bus_reward(r->bus, next, it, r->velocity[it], e->period, com);
            memcpy(r->com_prev, com, sizeof com);
            res->iterations = ++it;
            next_boundary += period_us;
            if (o->on_iteration)
                o->on_iteration(o->ctx, it, (double)next * 1e-6, r->velocity[it - 1]);
            if (apply_events(r, it, next, err))
                return CS_OUTCOME_INTERRUPTED;
        }
        if (cs_bus_deliver(r->bus, next, err))
            return CS_OUTCOME_INTERRUPTED;
        if (o->progress && wall_now() - last_print > 0.5) {
            last_print = wall_now();
            progress(r, (double)next * 1e-6, it, wall0, false);
        }
    }
    if (o->progress)
        progress(r, (double)e->iterations * e->period, it, wall0, true);
    return CS_OUTCOME_COMPLETED;
}

int cs_run(const cs_opts *o, cs_result *res, sh_err *err)
{
    run r = {0};
    *res = (cs_result){0};
    double wall0 = wall_now();
    int rc = setup(&r, o, err);
    if (rc == 0) {
        err->msg[0] = 0;
        res->outcome = loop(&r, o, res, err);
        rc = err->msg[0] ? -1 : 0;
        cs_bus_event(r.bus, (int64_t)res->iterations * llround(r.exp->period * 1e6),
                     GAITLEARN_EVENT_T_END, -1, cs_outcome_name(res->outcome));
        int n = res->iterations, tenth = n / 10 > 0 ? n / 10 : 1;
        res->mean_velocity_first = mean(r.velocity, 0, tenth < n ? tenth : n);
        res->mean_velocity_last = mean(r.velocity, n - tenth > 0 ? n - tenth : 0, n);
        res->sim_s = n * r.exp->period;
        for (int i = 0; i < r.n; i++)
            res->failed_modules += r.ctl[i].failed;
        res->physics_glitches = r.glitches_before + ph_world_glitches(r.world);
        sh_err bus_err = {0};
        /* An interrupted or failed run keeps what it logged as
         * run.lcmlog.part and writes no summary: nothing of it looks
         * complete, and nothing it wrote is thrown away. */
        cs_log_fate fate = rc == 0 && res->outcome != CS_OUTCOME_INTERRUPTED ? CS_LOG_KEEP
                                                                           : CS_LOG_PARTIAL;
        int bus_rc = cs_bus_deliver(r.bus, res->iterations * llround(r.exp->period * 1e6),
                                    &bus_err);
        if (bus_rc)
            fate = CS_LOG_PARTIAL;
        cs_watchdog_set_log(NULL, NULL, NULL);
        if (cs_bus_finish(r.bus, fate, bus_rc ? NULL : &bus_err) || bus_rc) {
            if (rc == 0)
                *err = bus_err;
            rc = -1;
        }
        r.bus = NULL;
        if (rc == 0 && fate == CS_LOG_KEEP)
            rc = write_summary(&r, o, res, err);
    } else if (r.bus) {
        cs_watchdog_set_log(NULL, NULL, NULL);
        cs_bus_finish(r.bus, CS_LOG_DISCARD, NULL);
    }
    res->wall_s = wall_now() - wall0;
    teardown(&r);
    return rc;
}
