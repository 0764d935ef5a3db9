/* cs_events: the experiment's events in a run: checked against the robot
 * before it starts, applied at the iteration boundaries (faults,
 * reactivations, connector commands, link faults, reconfigurations), and
 * self-reconfiguration sequences carried out step by step with their
 * latches logged. */
#include "cosim/cs_run_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cosim/cs_conflicts.h"
#include "cosim/cs_path.h"
#include "gaitlearn_event_t.h"

/* ---- before the run ------------------------------------------------------ */

/* A reconfiguration keeps every module and its controller: the target
 * robot must have the same modules, by name and type, in the same order. */
static int load_target(cs_trial *r, int k, sh_err *err)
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
static int load_sequence(cs_trial *r, int k, sh_err *err)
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

/* Events name modules and connectors of the robot: check them before the
 * run, so a typo fails at once with its line, not hours later. */
int cs_events_check(cs_trial *r, sh_err *err)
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

/* ---- reconfiguration without the motion ---------------------------------- */

/* Self-reconfiguration without the motion: the world is rebuilt as the
 * target robot at the same place (its centre of mass moved onto the old
 * one's in the ground plane), every module keeps its controller, and the
 * jump is not counted as travel.  (The published motion script forms no
 * new connections in this simulator: sim_host/README.md.) */
static int reconfigure(cs_trial *r, int k, int64_t now, sh_err *err)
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
static void withhold_driven(cs_trial *r)
{
    for (int i = 0; i < r->n; i++)
        cs_bus_withhold_reward(r->bus, i, rc_exec_drives(&r->reconf, i));
}

/* The latches that closed or opened since the last call go to the log
 * (log = false: only take the snapshot). */
static void log_latches(cs_trial *r, int64_t now, bool log)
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

static void start_sequence(cs_trial *r, int k, int64_t now)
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
void cs_events_tick_sequence(cs_trial *r, int64_t now)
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

void cs_events_mark_reward(cs_trial *r, int64_t now, int iteration)
{
    if (!rc_exec_active(&r->reconf))
        return;
    char detail[64];
    snprintf(detail, sizeof detail, "iteration %d", iteration);
    cs_bus_event(r->bus, now, GAITLEARN_EVENT_T_RECONF_REWARD, -1, detail);
}

/* Why the world refused a connector command, without the robot file's path
 * that sh_err puts first ("FILE: what"): a log holds no path of the machine. */
static const char *refusal(const sh_err *why, const rb_model *m)
{
    size_t n = strlen(m->file);
    return strncmp(why->msg, m->file, n) == 0 && strncmp(why->msg + n, ": ", 2) == 0 ? why->msg + n + 2
                                                                                      : why->msg;
}

int cs_events_apply(cs_trial *r, int iteration, int64_t now, sh_err *err)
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
                     rc ? refusal(&why, ph_world_model(r->world)) : "");
            cs_bus_event(r->bus, now, on ? GAITLEARN_EVENT_T_CONNECT : GAITLEARN_EVENT_T_DISCONNECT,
                         m, detail);
        }
    }
    return 0;
}
