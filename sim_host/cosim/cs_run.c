/* cs_run: one trial: set-up (the events' checks in cs_events.c, the
 * output folder in cs_folder.c), the co-simulation loop, the end (summary in
 * cs_summary.c). */
#include "cosim/cs_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/sh_version.h"
#include "cosim/cs_geometry.h"
#include "cosim/cs_path.h"
#include "cosim/cs_run_internal.h"
#include "cosim/cs_watchdog.h"
#include "gaitlearn_event_t.h"

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- setting up ---------------------------------------------------------- */

/* The log describes the run by itself: the robot and experiment files'
 * texts and hashes, the FMU's hash, each path as cs_path_record names it. */
static int record_inputs(cs_trial *r, sh_err *err)
{
    const cs_experiment *e = r->exp;
    cs_path_record(e->fmu, r->fmu_rec, sizeof r->fmu_rec);
    return cs_record_file(e->robot, &r->robot_rec, err) || cs_record_file(e->file, &r->exp_rec, err) ||
                   cs_sha256_file(e->fmu, r->fmu_sha256, err)
               ? -1
               : 0;
}

static void log_run_info(cs_trial *r, uint64_t seed)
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

/* The COMMANDS buffers, once the controllers say how many actuators each
 * module drives. */
static int commands_alloc(cs_trial *r, sh_err *err)
{
    r->cmd_at = calloc((size_t)r->n, sizeof *r->cmd_at);
    for (int i = 0; r->cmd_at && i < r->n; i++) {
        r->cmd_at[i] = r->n_cmd;
        r->n_cmd += r->ctl[i].n_act;
    }
    r->cmd_mode = calloc((size_t)r->n_cmd + 1, sizeof *r->cmd_mode);
    r->cmd = calloc((size_t)r->n_cmd + 1, sizeof *r->cmd);
    if (!r->cmd_at || !r->cmd_mode || !r->cmd)
        return sh_err_set(err, "sim_host", 0, "out of memory");
    r->cmd_changed = true; /* the first step is logged whatever it commands */
    return 0;
}

static int setup(cs_trial *r, const cs_opts *o, sh_err *err)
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
    if (cs_events_check(r, err))
        return -1;
    if (!(r->profile = ph_profile_choose(e->profile, r->model->mod[0].type, r->model->name,
                                         "profile", e->file, e->profile_line, err)))
        return -1;
    cs_falls_init(&r->falls, r->model);
    double steps = e->comm_step / r->profile->dt;
    r->substeps = (int)lround(steps);
    if (r->substeps < 1 || fabs(steps - r->substeps) > 1e-6)
        return sh_err_set(err, e->file, e->comm_step_line, "comm_step %g s is not a whole number of "
                          "physics steps of %g s (profile %s) (fix: a multiple of %g s, e.g. 0.05)",
                          e->comm_step, r->profile->dt, r->profile->name, r->profile->dt);
    if (cs_experiment_check_period(e, err))
        return -1;
    r->h_us = llround(e->comm_step * 1e6);
    cs_watchdog_enter("loading the binary (dlopen)", NULL, -1);
    r->fmu = fi_fmu_open(e->fmu, err);
    cs_watchdog_leave();
    if (!r->fmu)
        return cs_experiment_blame(e, e->fmu_line, e->fmu, "the FMU it names", err);
    if (cs_summary_strings_ok(r, err) || record_inputs(r, err))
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
    if (cs_folder_open(&r->folder, o->out_dir, o->overwrite, err))
        return -1;
    if (!(r->world = ph_world_create(r->model, r->profile, err)))
        return -1;
    if (!(r->bus = cs_bus_create(r->n, &e->links, o->seed, r->folder.log_path, err)))
        return -1;
    cs_watchdog_set_log(cs_bus_log_part(r->bus), cs_bus_flush_log, r->bus);
    if (cs_controllers_open(&r->ctl, r->fmu, r->model, e, o->seed, err))
        return -1;
    return commands_alloc(r, err);
}

static void teardown(cs_trial *r)
{
    free(r->cmd_mode);
    free(r->cmd);
    free(r->cmd_at);
    cs_controllers_close(r->ctl, r->n);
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
    cs_folder_close(&r->folder);
}

/* ---- one communication step ------------------------------------------------ */

/* `what` failed; a failed call adds the FMU's own message. */
static void fail_module(cs_trial *r, int i, int64_t now, const char *what, bool call)
{
    char detail[700];
    const char *said = call ? fi_inst_last_message(r->ctl[i].inst) : ""; /* the FMU's last log line */
    snprintf(detail, sizeof detail, "%s%s%s", what, *said ? ": " : "", said);
    r->ctl[i].failed = true;
    for (int k = 0; k < mt_get(r->model->mod[i].type)->n_joint; k++)
        ph_world_set_command(r->world, i, k, PH_MODE_VELOCITY, 0);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_FMU_FAILURE, i, detail);
}

static void feed_inputs(cs_trial *r, int64_t now)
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

static void take_outputs(cs_trial *r, int i, int64_t now)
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
        int at = r->cmd_at[i] + k;
        r->cmd_changed |= r->cmd_mode[at] != mode[k] || r->cmd[at] != cmd[k];
        r->cmd_mode[at] = mode[k];
        r->cmd[at] = cmd[k];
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

static void step_controllers(cs_trial *r, int64_t now, double t, double h)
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
    /* What the controllers commanded, whether or not a fault or a
     * reconfiguration held the joint: replay compares it. */
    if (r->cmd_changed)
        cs_bus_commands(r->bus, now, r->n_cmd, r->cmd_mode, r->cmd);
    r->cmd_changed = false;
}

/* ---- iteration boundaries ------------------------------------------------- */

static double reward_of(const cs_trial *r, const double com[3])
{
    double d[3] = {com[0] - r->com_prev[0], com[1] - r->com_prev[1], com[2] - r->com_prev[2]};
    if (r->exp->horizontal_reward)
        d[1] = 0; /* y is up: bobbing is not travelling */
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / r->exp->period;
}

/* ---- the run's log and results --------------------------------------------- */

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

static void log_poses(cs_trial *r, int64_t now)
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

static double mean(const double *v, int from, int to)
{
    double s = 0;
    for (int i = from; i < to; i++)
        s += v[i];
    return to > from ? s / (to - from) : 0;
}

static void progress(const cs_trial *r, double sim, int it, double wall0, bool done)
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
static cs_outcome physics_failure(cs_trial *r, int64_t now, cs_result *res)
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
static bool fall_ends_trial(cs_trial *r, int health, int64_t now, cs_result *res)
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

static cs_outcome loop(cs_trial *r, const cs_opts *o, cs_result *res, sh_err *err)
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
        cs_events_tick_sequence(r, next);
        r->now_us = next;
        if (fall_ends_trial(r, health, next, res))
            return CS_OUTCOME_FELL;
        if (next >= next_boundary) {
            double com[3];
            ph_world_com(r->world, com);
            r->velocity[it] = reward_of(r, com);
            cs_events_mark_reward(r, next, it);
            cs_bus_reward(r->bus, next, it, r->velocity[it], e->period, com);
            memcpy(r->com_prev, com, sizeof com);
            res->iterations = ++it;
            next_boundary += period_us;
            if (o->on_iteration)
                o->on_iteration(o->ctx, it, (double)next * 1e-6, r->velocity[it - 1]);
            if (cs_events_apply(r, it, next, err))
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
    cs_trial r = {0};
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
            rc = cs_summary_write(&r, o, res, err);
    } else if (r.bus) {
        cs_watchdog_set_log(NULL, NULL, NULL);
        cs_bus_finish(r.bus, CS_LOG_DISCARD, NULL);
    }
    res->wall_s = wall_now() - wall0;
    teardown(&r);
    return rc;
}
