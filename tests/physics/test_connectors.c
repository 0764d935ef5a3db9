/* Connector tests: latches hold under gravity and load, disconnect takes
 * MT_DISCONNECT_TIME and separates, connect latches only in range and
 * aligned, and the connection graph follows. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "common/sh_math.h"
#include "gait/gt_gait.h"
#include "tp_util.h"

#define ROT_HEAD "name: t\nmodules:\n" \
    "  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90], [x, 90]]}\n" \
    "  - {name: b, type: atron, pos: [1, 1, 0], rot: [[z, 135], [x, 90]]}\n" \
    "connections:\n  - [a.7, b.4]\n"

#define DEG (SH_PI / 180.0)

/* Two modules lying side by side (crawler x1-x2); b's free hemisphere is
 * driven round against the ground, so the latch carries gravity and the
 * motor's reaction. Returns the worst latch drift over 10 s. */
static double pair_drift(const char *profile)
{
    sh_err err;
    rb_model *m = tp_load_text(
        "name: ground-pair\nmodules:\n"
        "  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}\n"
        "  - {name: b, type: atron, pos: [1, 0, -1], rot: [[z, 135]]}\n"
        "connections:\n  - [b.4, a.7]\n", &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find(profile));
    tp_run(w, 1.0);
    double worst = 0;
    for (int i = 0; i < 1000; i++) {
        ph_world_set_command(w, 1, 0, PH_MODE_VELOCITY, i < 500 ? 10.0 : -10.0);
        ph_world_step(w, 1);
        double gap = ph_world_max_latch_gap(w);
        worst = gap > worst ? gap : worst;
    }
    cr_expect(ph_world_attached(w, 1, 4, NULL, NULL));
    ph_world_destroy(w);
    rb_model_free(m);
    return worst;
}

Test(connectors, pair_holds_under_gravity_and_load)
{
    double merged = pair_drift("ussr"), fixed = pair_drift("ussr-fixed");
    cr_log_info("pair under load 10 s: worst latch drift %.4f mm (ussr), "
                "%.4f mm (ussr-fixed)", merged * 1000, fixed * 1000);
    cr_expect(merged < 0.001, "connector drift %.3f mm", merged * 1000);
}

/* The millipede walking with its best gait: feet hang off the legs and the
 * whole robot's weight goes through the latches. (With USSR's fixed joints
 * under 15 quickstep iterations this drifts by ~7 mm, sim_host/README.md.) */
Test(connectors, latches_hold_walking_millipede)
{
    rb_model *m = tp_load("robots/atron-millipede-L04.yaml");
    sh_err err;
    gt_gait *g = gt_gait_load("robots/gaits/millipede-best.yaml", m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr"));
    tp_run(w, 1.0);
    gt_run run;
    gt_run_init(&run, g, 0);
    double worst = 0;
    for (int i = 0; i < 1400; i++) {
        gt_apply(g, &run, w, i * 0.01);
        ph_world_step(w, 1);
        double gap = ph_world_max_latch_gap(w);
        worst = gap > worst ? gap : worst;
    }
    cr_log_info("millipede walking 14 s: worst connector drift %.3f mm",
                worst * 1000);
    cr_expect(worst < 0.001, "connector drift %.3f mm", worst * 1000);
    cr_expect_eq(ph_world_n_connections(w), m->n_link);
    ph_world_destroy(w);
    gt_gait_free(g);
    rb_model_free(m);
}

/* A pair floating without gravity (USSR damping keeps it still): b is
 * latched with its male connector 2 to a's female 3. */
static const char *pair_yaml =
    "name: pair\nmodules:\n"
    "  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [x, 90]]}\n"
    "  - {name: b, type: atron, pos: [1, 1, 0], rot: [[z, 45], [y, 90]]}\n"
    "connections:\n  - [b.2, a.3]\n";

static ph_world *pair_world(rb_model **m)
{
    sh_err err;
    *m = tp_load_text(pair_yaml, &err, NULL, 0);
    cr_assert_not_null(*m, "%s", err.msg);
    ph_profile p = *ph_profile_find("ussr");
    p.gravity = 0;
    return tp_world(*m, &p);
}

static void disconnect_pair(ph_world *w)
{
    sh_err err;
    cr_assert_eq(ph_world_disconnect(w, 1, 2, &err), 0, "%s", err.msg);
    tp_run(w, MT_DISCONNECT_TIME - 0.1);
    cr_expect(ph_world_attached(w, 0, 3, NULL, NULL), "released too early");
    tp_run(w, 0.2);
    cr_expect(!ph_world_attached(w, 0, 3, NULL, NULL), "still latched");
    cr_expect(!ph_world_attached(w, 1, 2, NULL, NULL));
}

static int try_connect(ph_world *w, double *gap, double *mis)
{
    sh_err err;
    cr_assert_eq(ph_world_connect(w, 1, 2, &err), 0, "%s", err.msg);
    tp_run(w, MT_CONNECT_TIME - 0.05);
    *gap = tp_conn_gap(w, 1, 2, 0, 3);
    *mis = tp_conn_misalign(w, 1, 2, 0, 3);
    tp_run(w, 0.1);
    return ph_world_attached(w, 1, 2, NULL, NULL);
}

Test(connectors, only_male_side_acts)
{
    rb_model *m;
    ph_world *w = pair_world(&m);
    sh_err err;
    cr_expect_eq(ph_world_disconnect(w, 0, 3, &err), -1);
    cr_expect(strstr(err.msg, "female") != NULL, "%s", err.msg);
    int pm, pc;
    cr_assert(ph_world_attached(w, 0, 3, &pm, &pc));
    cr_expect(pm == 1 && pc == 2, "graph says a.3 -> %d.%d", pm, pc);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(connectors, reconnects_when_aligned_in_range)
{
    rb_model *m;
    ph_world *w = pair_world(&m);
    disconnect_pair(w);
    double gap, mis;
    cr_expect(try_connect(w, &gap, &mis), "did not re-attach (gap %.1f mm, "
              "%.1f deg)", gap * 1000, mis / DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Turning a's upper hemisphere moves its connector around a's axis: far
 * enough for 'misaligned but in range', or out of range. */
static void turn_a(ph_world *w, double deg)
{
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, deg * DEG);
    tp_run(w, 4.0);
}

Test(connectors, refuses_misaligned)
{
    rb_model *m;
    ph_world *w = pair_world(&m);
    disconnect_pair(w);
    turn_a(w, 60);
    double gap, mis;
    int ok = try_connect(w, &gap, &mis);
    cr_log_info("misaligned case: gap %.1f mm, %.1f deg off", gap * 1000,
                mis / DEG);
    cr_assert(gap < MT_CONNECT_RANGE, "setup: gap %.1f mm not in range",
              gap * 1000);
    cr_assert(mis > MT_ALIGN_MAX_ANGLE, "setup: only %.1f deg off", mis / DEG);
    cr_expect(!ok, "latched although misaligned");
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(connectors, refuses_out_of_range)
{
    rb_model *m;
    ph_world *w = pair_world(&m);
    disconnect_pair(w);
    turn_a(w, 180);
    double gap, mis;
    int ok = try_connect(w, &gap, &mis);
    cr_log_info("out-of-range case: gap %.1f mm", gap * 1000);
    cr_assert(gap > MT_CONNECT_RANGE, "setup: gap %.1f mm", gap * 1000);
    cr_expect(!ok, "latched out of range");
    cr_expect_eq(ph_world_conn_state(w, 1, 2), PH_CONN_FREE);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Under gravity a released foot stays behind when its leg lifts. */
Test(connectors, disconnect_separates_under_gravity)
{
    rb_model *m = tp_load("robots/atron-millipede-L04.yaml");
    ph_world *w = tp_world(m, ph_profile_find("ussr"));
    tp_run(w, 1.0);
    int leg = rb_model_find(m, "xleg0"), foot = rb_model_find(m, "xfoot0");
    sh_err err;
    cr_assert_eq(ph_world_disconnect(w, foot, 0, &err), 0, "%s", err.msg);
    tp_run(w, MT_DISCONNECT_TIME + 0.05);
    /* Lift the leg away from the released foot. */
    ph_world_set_command(w, leg, 0, PH_MODE_POSITION, -90 * DEG);
    tp_run(w, 3.0);
    double gap = tp_conn_gap(w, foot, 0, leg, 3);
    cr_log_info("released foot: %.1f mm from its leg after 3 s", gap * 1000);
    cr_expect(gap > MT_CONNECT_RANGE, "only %.1f mm apart", gap * 1000);
    cr_expect_eq(ph_world_n_connections(w), m->n_link - 1);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Modules that are not latched collide (sim_host/README.md: only latched
 * ones do not): a pair, one module above and beside the other, released,
 * ends with its centres at least the modules' touching distance apart
 * (0.113 m at the lattice's neighbour spacing), not with the upper one
 * fallen into the lower one (0.08 m straight below where it was). */
Test(connectors, released_modules_collide)
{
    sh_err err;
    rb_model *m = tp_load_text(ROT_HEAD, &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_default(m->mod[0].type));
    double a[3], b[3], R[9];
    ph_world_module_pose(w, 0, a, R);
    ph_world_module_pose(w, 1, b, R);
    cr_assert_gt(b[1] - a[1], 0.07, "b starts above a");
    cr_assert_eq(ph_world_disconnect(w, 1, 4, &err), 0, "%s", err.msg);
    tp_run(w, MT_DISCONNECT_TIME + 1.5); /* the latch opens after MT_DISCONNECT_TIME */
    cr_assert_eq(ph_world_n_connections(w), 0, "the latch is still closed");
    ph_world_module_pose(w, 0, a, R);
    ph_world_module_pose(w, 1, b, R);
    double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                    (a[2] - b[2]) * (a[2] - b[2]));
    cr_expect_gt(d, 0.1, "the released modules' centres are %.4f m apart: one went into the other", d);
    ph_world_destroy(w);
    rb_model_free(m);
}
