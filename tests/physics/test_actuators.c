/* Actuator tests on the real ODE world: ATRON speed, position mode with the
 * brake, shortest-way targets, joint limits (ATRON and M-TRAN) and the sign
 * convention of the joint angle. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>

#include "common/sh_math.h"
#include "tp_util.h"

#define DEG (SH_PI / 180.0)

/* One ATRON standing on its south pole (axis vertical), so the upper
 * hemisphere turns freely. */
static const char *one_atron(const char *type, char *buf, size_t n)
{
    snprintf(buf, n,
             "name: one\nmodules:\n  - {name: a, type: %s, pos: [0, 0, 0], "
             "rot: [[z, 45], [x, 90]]}\n", type);
    return buf;
}

static ph_world *one_world(const char *type, rb_model **m)
{
    sh_err err;
    char yaml[256];
    *m = tp_load_text(one_atron(type, yaml, sizeof yaml), &err, NULL, 0);
    cr_assert_not_null(*m, "%s", err.msg);
    ph_world *w = tp_world(*m, ph_profile_find("ussr"));
    tp_run(w, 1.0);
    return w;
}

Test(actuators, atron_turns_360_in_6s)
{
    rb_model *m;
    ph_world *w = one_world("atron", &m);
    double a0 = ph_world_joint_angle(w, 0, 0), t0 = ph_world_time(w);
    ph_world_set_command(w, 0, 0, PH_MODE_VELOCITY, 100.0); /* clipped */
    double prev = a0, tp = t0;
    while (ph_world_joint_angle(w, 0, 0) - a0 < 2 * SH_PI) {
        prev = ph_world_joint_angle(w, 0, 0);
        tp = ph_world_time(w);
        ph_world_step(w, 1);
        cr_assert(ph_world_time(w) - t0 < 10.0, "no full turn in 10 s");
    }
    /* Interpolate the crossing inside the last step. */
    double a1 = ph_world_joint_angle(w, 0, 0), dt = ph_world_profile(w)->dt;
    double t = tp + dt * (a0 + 2 * SH_PI - prev) / (a1 - prev) - t0;
    cr_log_info("ATRON 360 deg in %.3f s", t);
    cr_expect(fabs(t - 6.0) <= 0.18, "360 deg took %.3f s, want 6.0 +- 3 %%", t);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(actuators, atron_position_reaches_and_holds)
{
    rb_model *m;
    ph_world *w = one_world("atron", &m);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, 90 * DEG);
    tp_run(w, 3.0);
    double worst = 0;
    for (int i = 0; i < 500; i++) {
        ph_world_step(w, 1);
        double e = fabs(ph_world_joint_angle(w, 0, 0) - 90 * DEG);
        worst = e > worst ? e : worst;
    }
    cr_log_info("position hold: worst error %.3f deg over 5 s", worst / DEG);
    cr_expect(worst < 1 * DEG, "hold error %.3f deg", worst / DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(actuators, atron_position_goes_shortest_way)
{
    rb_model *m;
    ph_world *w = one_world("atron", &m);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, 350 * DEG);
    double hi = -1e9;
    for (int i = 0; i < 300; i++) {
        ph_world_step(w, 1);
        double a = ph_world_joint_angle(w, 0, 0);
        hi = a > hi ? a : hi;
    }
    double a = ph_world_joint_angle(w, 0, 0);
    cr_expect(fabs(a - (-10 * DEG)) < 1 * DEG, "ended at %.2f deg, want -10",
              a / DEG);
    cr_expect(hi < 1 * DEG, "went the long way (max %.2f deg)", hi / DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Positive angle = south hemisphere turned counter-clockwise about the
 * module's +z axis relative to north (right-hand rule). */
Test(actuators, atron_angle_sign_convention)
{
    rb_model *m;
    ph_world *w = one_world("atron", &m);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, 90 * DEG);
    tp_run(w, 3.0);
    double pn[3], Rn[9], ps[3], Rs[9], rel[9], Rnt[9];
    ph_world_part_pose(w, 0, 0, pn, Rn);
    ph_world_part_pose(w, 0, 1, ps, Rs);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Rnt[3 * i + j] = Rn[3 * j + i];
    sh_m3_mul(rel, Rnt, Rs); /* south in the north frame */
    double ang = atan2(rel[3], rel[0]);
    cr_expect(fabs(ang - 90 * DEG) < 1 * DEG, "relative rotation %.2f deg",
              ang / DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}

static double drive_extreme(ph_world *w, int mod, int joint, double vel,
                            double seconds)
{
    double worst = 0;
    ph_world_set_command(w, mod, joint, PH_MODE_VELOCITY, vel);
    int n = (int)lround(seconds / ph_world_profile(w)->dt);
    for (int i = 0; i < n; i++) {
        ph_world_step(w, 1);
        double a = fabs(ph_world_joint_angle(w, mod, joint));
        worst = a > worst ? a : worst;
    }
    return worst;
}

Test(actuators, atron_limited_never_passes_90)
{
    rb_model *m;
    ph_world *w = one_world("atron-limited", &m);
    double hi = drive_extreme(w, 0, 0, 10.0, 5.0);
    double lo = drive_extreme(w, 0, 0, -10.0, 5.0);
    cr_log_info("limited ATRON: max |angle| %.3f / %.3f deg", hi / DEG, lo / DEG);
    cr_expect(hi <= 90.5 * DEG && lo <= 90.5 * DEG, "passed the limit: %.3f "
              "%.3f deg", hi / DEG, lo / DEG);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, 120 * DEG);
    tp_run(w, 5.0);
    double a = ph_world_joint_angle(w, 0, 0);
    cr_expect(fabs(a - 90 * DEG) < 1 * DEG, "target clipped to 90: got %.2f",
              a / DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(actuators, mtran_joints_stay_within_90)
{
    sh_err err;
    rb_model *m = tp_load_text("name: one-mtran\nmodules:\n  - {name: a, type: "
                               "mtran, pos: [0, 0, 0], rot: [[x, -90]]}\n",
                               &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    tp_run(w, 1.0);
    double worst = 0;
    for (int round = 0; round < 3; round++)
        for (int j = 0; j < 2; j++) {
            double a = drive_extreme(w, 0, j, round % 2 ? -10.0 : 10.0, 2.0);
            worst = a > worst ? a : worst;
        }
    cr_log_info("M-TRAN: max |angle| %.3f deg", worst / DEG);
    cr_expect(worst <= 90.5 * DEG, "M-TRAN passed the limit: %.3f deg",
              worst / DEG);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, 30 * DEG);
    ph_world_set_command(w, 0, 1, PH_MODE_POSITION, -30 * DEG);
    tp_run(w, 3.0);
    cr_expect(fabs(ph_world_joint_angle(w, 0, 0) - 30 * DEG) < 1 * DEG);
    cr_expect(fabs(ph_world_joint_angle(w, 0, 1) + 30 * DEG) < 1 * DEG);
    ph_world_destroy(w);
    rb_model_free(m);
}
