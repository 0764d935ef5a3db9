/* The experiment's events in a run (cs_events.c) as sim_host/cosim/README.md,
 * "Experiment files", defines them, on the crawler's real world: checked
 * against the robot before the run (an iteration that never comes, a module
 * or male connector the robot lacks, a reconfiguration to other modules are
 * refused with the file and line), applied at the start of their iteration
 * only (fault, reactivation, links, connector commands, reconfiguration)
 * and each logged as an EVENT. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_math.h"
#include "cosim/cs_run_internal.h"
#include "gaitlearn_event_t.h"
#include "tc_util.h"
#include "tp_util.h"

/* Relative to the checkout's top, where the tests run; never written: it
 * names the folder the experiment's paths are relative to. */
#define EXP_FILE "tools/experiments/events-test.yaml"

static cs_experiment experiment;
static cs_trial r;

/* The crawler with `events` (YAML lines); the trial as cs_run sets it up,
 * without controllers.  Returns cs_events_check's result. */
static int trial(const char *events, sh_err *err)
{
    char text[4096];
    snprintf(text, sizeof text, "robot: ../../robots/atron-crawler.yaml\nfmu: ../../build/fmus/atron_basic.fmu\n"
             "period: 7.0\ncomm_step: 0.05\niterations: 10\nevents:\n%s", events);
    sh_err e;
    cr_assert_eq(cs_experiment_load_text(EXP_FILE, text, &experiment, &e), 0, "%s", e.msg);
    memset(&r, 0, sizeof r);
    r.exp = &experiment;
    cr_assert_eq(rb_model_load(experiment.robot, &r.model, &e), 0, "%s", e.msg);
    r.profile = ph_profile_find("ussr");
    cr_assert_not_null(r.profile);
    r.world = ph_world_create(r.model, r.profile, &e);
    cr_assert_not_null(r.world, "%s", e.msg);
    r.bus = tc_bus;
    r.n = r.model->n_mod;
    r.faulted = calloc((size_t)r.n, sizeof *r.faulted);
    r.fault_angle = calloc((size_t)r.n, sizeof *r.fault_angle);
    r.latch = calloc((size_t)r.n, sizeof *r.latch);
    cr_assert(r.faulted && r.fault_angle && r.latch);
    return cs_events_check(&r, err);
}

/* What trial() made, freed as cs_run's teardown does. */
static void release(void)
{
    if (r.world)
        ph_world_destroy(r.world);
    rb_model_free(r.model);
    for (int k = 0; k < CS_MAX_EVENTS; k++) {
        rb_model_free(r.targets[k]);
        free(r.seqs[k]);
    }
    free(r.faulted);
    free(r.fault_angle);
    free(r.latch);
    memset(&r, 0, sizeof r);
}

static void apply(int iteration)
{
    sh_err e;
    cr_assert_eq(cs_events_apply(&r, iteration, (int64_t)(iteration - 1) * 7000000, &e), 0, "%s", e.msg);
}

static int mod(const char *name)
{
    int m = rb_model_find(r.model, name);
    cr_assert_geq(m, 0, "%s", name);
    return m;
}

TestSuite(events, .init = tc_bus_open, .fini = tc_bus_close);

Test(events, a_fault_holds_its_module_from_its_iteration_until_reactivated)
{
    sh_err e;
    cr_assert_eq(trial("  - {iteration: 2, fault: x3, angle_deg: 90}\n"
                       "  - {iteration: 4, reactivate: x3}\n", &e), 0, "%s", e.msg);
    int x3 = mod("x3");
    apply(1);
    cr_expect_eq(r.faulted[x3], 0, "a fault of iteration 2 applied at 1");
    apply(2);
    cr_expect_eq(r.faulted[x3], 1);
    cr_expect_float_eq(r.fault_angle[x3], SH_PI / 2, 1e-12);
    tp_run(r.world, 3.0);
    double a = ph_world_joint_angle(r.world, x3, 0);
    cr_expect(fabs(a - SH_PI / 2) < 0.05, "x3 held at %.3f rad, not pi/2", a);
    apply(3);
    cr_expect_eq(r.faulted[x3], 1, "still held in iteration 3");
    apply(4);
    cr_expect_eq(r.faulted[x3], 0, "reactivated in iteration 4");
    tc_event ev[8];
    int n = tc_bus_events(ev, 8);
    cr_assert_eq(n, 2, "%d events", n);
    cr_expect_eq(ev[0].kind, GAITLEARN_EVENT_T_FAULT);
    cr_expect_eq(ev[0].module, x3);
    cr_expect_str_eq(ev[0].detail, "stopped at 90.0 deg");
    cr_expect_eq(ev[0].utime, 7000000, "logged at the start of iteration 2");
    cr_expect_eq(ev[1].kind, GAITLEARN_EVENT_T_REACTIVATION);
    cr_expect_eq(ev[1].module, x3);
    release();
}

Test(events, a_links_event_changes_the_link_model_from_its_iteration)
{
    sh_err e;
    cr_assert_eq(trial("  - {iteration: 3, links: {loss: 1}}\n", &e), 0, "%s", e.msg);
    apply(2);
    cs_bus_send(r.bus, 7000000, 50000, 0, 7, 1, 4, 11);
    cr_assert_eq(cs_bus_deliver(r.bus, 7000000, &e), 0, "%s", e.msg);
    cr_expect_eq(cs_bus_take_message(r.bus, 1, 4), 11, "delivered before the event");
    apply(3);
    cs_bus_send(r.bus, 14000000, 50000, 0, 7, 1, 4, 12);
    cr_assert_eq(cs_bus_deliver(r.bus, 14000000, &e), 0, "%s", e.msg);
    cr_expect_eq(cs_bus_take_message(r.bus, 1, 4), 0, "lost after it");
    tc_event ev[4];
    cr_assert_eq(tc_bus_events(ev, 4), 1);
    cr_expect_eq(ev[0].kind, GAITLEARN_EVENT_T_LINK_FAULTS);
    cr_expect_eq(ev[0].module, -1);
    cr_expect(strncmp(ev[0].detail, "loss 1 delay_steps 0 ", 21) == 0, "%s", ev[0].detail);
    release();
}

/* x2.4 (male) is latched to x1.7 in the crawler: a disconnect opens it
 * (2 s), a connect of a latched connector is refused and says why. */
Test(events, connector_commands_act_on_the_world_and_a_refusal_is_logged)
{
    sh_err e;
    cr_assert_eq(trial("  - {iteration: 2, connect: x2.4}\n"
                       "  - {iteration: 3, disconnect: x2.4}\n", &e), 0, "%s", e.msg);
    int x1 = mod("x1"), x2 = mod("x2"), pm = -1, pc = -1;
    cr_assert(ph_world_attached(r.world, x2, 4, &pm, &pc) && pm == x1 && pc == 7, "setup: x2.4 ~ x1.7");
    apply(2);
    apply(3);
    tp_run(r.world, 2.5);
    cr_expect(!ph_world_attached(r.world, x2, 4, &pm, &pc), "x2.4 still latched after the disconnect");
    tc_event ev[4];
    cr_assert_eq(tc_bus_events(ev, 4), 2);
    cr_expect_eq(ev[0].kind, GAITLEARN_EVENT_T_CONNECT);
    cr_expect_eq(ev[0].module, x2);
    /* the reason, without the robot file's path: a log holds none of the machine's */
    cr_expect_str_eq(ev[0].detail, "connector 4: refused: connector x2.4 is busy or connected (fix: wait, "
                     "or disconnect first)");
    cr_expect_eq(ev[1].kind, GAITLEARN_EVENT_T_DISCONNECT);
    cr_expect_str_eq(ev[1].detail, "connector 4");
    release();
}

/* The crawler rebuilt as the quadruped (the same modules): the new world
 * is the target's, its centre of mass where the crawler's was in the
 * ground plane, a held module still held. */
Test(events, a_reconfiguration_rebuilds_the_world_in_place)
{
    sh_err e;
    cr_assert_eq(trial("  - {iteration: 2, fault: y1, angle_deg: 45}\n"
                       "  - {iteration: 3, reconfigure: ../../robots/atron-quadruped.yaml}\n", &e),
                 0, "%s", e.msg);
    tp_run(r.world, 1.0);
    apply(2);
    double before[3], after[3];
    ph_world_com(r.world, before);
    const ph_world *old = r.world;
    apply(3);
    cr_expect_neq(r.world, old, "the world was not rebuilt");
    cr_expect_str_eq(ph_world_model(r.world)->name, "atron-quadruped");
    ph_world_com(r.world, after);
    cr_expect_float_eq(after[0], before[0], 1e-9);
    cr_expect_float_eq(after[2], before[2], 1e-9);
    cr_expect_eq(r.faulted[mod("y1")], 1, "the fault survives the rebuild");
    tp_run(r.world, 3.0);
    double a = ph_world_joint_angle(r.world, mod("y1"), 0);
    cr_expect(fabs(a - SH_PI / 4) < 0.05, "y1 held at %.3f rad, not pi/4", a);
    tc_event ev[4];
    cr_assert_eq(tc_bus_events(ev, 4), 2);
    cr_expect_eq(ev[1].kind, GAITLEARN_EVENT_T_RECONFIGURATION);
    cr_expect_str_eq(ev[1].detail, "robots/atron-quadruped.yaml");
    release();
}

static void refused(const char *events, const char *why)
{
    sh_err e = {0};
    cr_expect_neq(trial(events, &e), 0, "accepted: %s", events);
    cr_expect(strstr(e.msg, why), "%s: %s", events, e.msg);
    cr_expect(strstr(e.msg, "events-test.yaml:7: "), "the file and line: %s", e.msg);
    release();
}

Test(events, events_the_robot_or_the_run_cannot_have_are_refused_before_it)
{
    refused("  - {iteration: 0, fault: x3}\n", "event at iteration 0 is never applied: the run has "
            "iterations 1 to 10");
    refused("  - {iteration: 11, fault: x3}\n", "event at iteration 11 is never applied");
    refused("  - {iteration: 2, fault: z9}\n", "no module named z9 in");
    refused("  - {iteration: 2, connect: x2.7}\n", "x2.7 is not a male connector of module type atron "
            "(fix: connect and disconnect act from the male side: 0, 2, 4, 6)");
    refused("  - {iteration: 2, reconfigure: ../../robots/atron-snake7.yaml}\n",
            "is not a reconfiguration of");
}
