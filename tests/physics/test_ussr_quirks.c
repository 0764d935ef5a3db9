/* The USSR quirks as profile switches (sim_host/README.md, "USSR as it
 * ran"): each switch, on a tiny world, changes what it says and nothing is
 * changed when it is off. White-box where the quirk is a number ODE holds
 * (masses, motor parameters, contact counts), so the tests include the
 * world's internals. Also: each M-TRAN robot rests on the parts the paper's
 * Fig. 1 shows on the ground. */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "common/sh_math.h"
#include "physics/ph_internal.h"
#include "tp_util.h"

#define DEG (SH_PI / 180.0)

static const char *one_atron =
    "name: one-atron\nmodules:\n"
    "  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [x, 90]]}\n";
static const char *one_limited =
    "name: one-limited\nmodules:\n"
    "  - {name: a, type: atron-limited, pos: [0, 0, 0], rot: [[z, 45], [x, 90]]}\n";
static const char *one_mtran =
    "name: one-mtran\nmodules:\n"
    "  - {name: a, type: mtran, pos: [0, 0, 0], rot: [[x, -90]]}\n";

static rb_model *load(const char *yaml)
{
    sh_err err;
    rb_model *m = tp_load_text(yaml, &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    return m;
}

/* A profile by name with one field changed by the caller. */
static ph_profile prof(const char *name)
{
    const ph_profile *p = ph_profile_find(name);
    cr_assert_not_null(p, "profile %s missing", name);
    return *p;
}

static void body_mass(const ph_world *w, int mod, int part, dMass *out)
{
    dBodyGetMass(ph_part_body(w, mod, part), out);
}

Test(ussr_quirks, every_listed_profile_exists)
{
    char names[1024];
    snprintf(names, sizeof names, "%s", ph_profile_names());
    int n = 0;
    for (char *tok = strtok(names, ", "); tok; tok = strtok(NULL, ", "), n++)
        cr_expect_not_null(ph_profile_find(tok), "listed profile %s not found", tok);
    cr_expect_geq(n, 20);
}

/* odejava rescaled its default box: 0.4 kg hemisphere, 0.4/6 kg m^2. */
Test(ussr_quirks, box_inertia_sets_hemisphere_inertia)
{
    rb_model *m = load(one_atron);
    ph_profile on = prof("ussr+inertia"), off = prof("ussr");
    ph_world *a = tp_world(m, &on), *b = tp_world(m, &off);
    for (int part = 0; part < 2; part++) {
        dMass ma, mb;
        body_mass(a, 0, part, &ma);
        body_mass(b, 0, part, &mb);
        cr_log_info("hemisphere %d: %.4f kg, I %.3e (switch on) / %.4f kg, I %.3e (off)",
                    part, ma.mass, ma.I[0], mb.mass, mb.I[0]);
        cr_expect_float_eq(ma.mass, 0.4, 1e-9);
        cr_expect_float_eq(mb.mass, 0.4, 1e-9);
        for (int k = 0; k < 3; k++) {
            cr_expect_float_eq(ma.I[5 * k], 0.4 / 6, 1e-9, "axis %d", k);
            cr_expect_float_eq(mb.I[5 * k], 0.4 * 0.4 * 0.0577 * 0.0577, 1e-9);
        }
    }
    /* The M-TRAN switch is separate: ATRON inertia alone leaves M-TRAN be. */
    rb_model *mt = load(one_mtran);
    ph_world *c = tp_world(mt, &on);
    dMass ms;
    body_mass(c, 0, 2, &ms);
    cr_expect_float_eq(ms.mass, 0.2, 1e-9);
    ph_world_destroy(c);
    ph_world_destroy(a);
    ph_world_destroy(b);
    rb_model_free(mt);
    rb_model_free(m);
}

/* USSR: north 0.2 kg (I 0.2/6), south 0.05 kg (I 0.05/6), link ODE's
 * default 1 kg, 1 kg m^2; ours 0.2 / 0.02 / 0.2. */
Test(ussr_quirks, mtran_masses_as_ussr_set_them)
{
    rb_model *m = load(one_mtran);
    ph_profile on = prof("ussr-mtran+masses"), off = prof("ussr-mtran");
    ph_world *a = tp_world(m, &on), *b = tp_world(m, &off);
    static const double want_m[3] = {0.2, 1.0, 0.05}, want_i[3] = {0.2 / 6, 1.0, 0.05 / 6};
    static const double ours_m[3] = {0.2, 0.02, 0.2};
    for (int part = 0; part < 3; part++) {
        dMass ma, mb;
        body_mass(a, 0, part, &ma);
        body_mass(b, 0, part, &mb);
        cr_log_info("M-TRAN part %d: %.3f kg, I %.4f (USSR) / %.3f kg (ours)",
                    part, ma.mass, ma.I[0], mb.mass);
        cr_expect_float_eq(ma.mass, want_m[part], 1e-9, "part %d", part);
        cr_expect_float_eq(mb.mass, ours_m[part], 1e-9, "part %d", part);
        for (int k = 0; k < 3; k++)
            cr_expect_float_eq(ma.I[5 * k], want_i[part], 1e-9, "part %d axis %d", part, k);
    }
    ph_world_destroy(a);
    ph_world_destroy(b);
    rb_model_free(m);
}

/* USSR's 50 contacts per pair against our 8: an ATRON resting on its flat
 * pole cap touches the ground at more than 8 hull vertices. Counts the
 * contact joints one collision pass creates. */
static int ground_contacts(const ph_profile *p)
{
    rb_model *m = load(one_atron);
    ph_world *w = tp_world(m, p);
    tp_run(w, 0.5);
    dSpaceCollide(w->space, w, ph_contact_near);
    int n = 0;
    for (int i = 0; i < w->n_body; i++)
        n += dBodyGetNumJoints(w->body[i]);
    int hinges = 0;
    for (int j = 0; j < 1; j++)
        hinges += w->mod[0].hinge[j] != NULL;
    dJointGroupEmpty(w->contacts);
    ph_world_destroy(w);
    rb_model_free(m);
    return n - 2 * hinges; /* the hinge is counted on both bodies */
}

Test(ussr_quirks, contacts_per_pair)
{
    ph_profile on = prof("ussr+contacts50"), off = prof("ussr");
    int a = ground_contacts(&on), b = ground_contacts(&off);
    cr_log_info("ATRON on its pole cap: %d ground contacts (50 per pair), %d (8)", a, b);
    cr_expect_eq(b, 8, "8 per pair caps the count");
    cr_expect_gt(a, 8, "50 per pair keeps every contact");
    cr_expect_leq(a, 50);
}

/* Spin the hinge at full speed, then command a tenth of it: the guard sees
 * the hinge faster than commanded and brakes to zero at 15 N m in that
 * step; without it the motor holds the new speed at 3 N m. */
static void guard_step(const ph_profile *p, double *vel, double *fmax, double *rate)
{
    rb_model *m = load(one_atron);
    ph_world *w = tp_world(m, p);
    tp_run(w, 0.5);
    double vmax = mt_get(MT_ATRON)->joint[0].max_vel;
    ph_world_set_command(w, 0, 0, PH_MODE_VELOCITY, vmax);
    tp_run(w, 1.0);
    ph_world_set_command(w, 0, 0, PH_MODE_VELOCITY, 0.1 * vmax);
    ph_world_step(w, 1);
    dJointID h = w->mod[0].hinge[0];
    *vel = dJointGetHingeParam(h, dParamVel);
    *fmax = dJointGetHingeParam(h, dParamFMax);
    *rate = dJointGetHingeAngleRate(h);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(ussr_quirks, overshoot_guard_brakes_at_15_nm)
{
    ph_profile on = prof("ussr+guard"), off = prof("ussr");
    double v1, f1, r1, v0, f0, r0;
    guard_step(&on, &v1, &f1, &r1);
    guard_step(&off, &v0, &f0, &r0);
    double vmax = mt_get(MT_ATRON)->joint[0].max_vel;
    cr_log_info("full speed, then 10 %%: guard vel %.3f at %.1f N m, rate %.4f rad/s; "
                "none vel %.3f at %.1f N m, rate %.4f", v1, f1, r1, v0, f0, r0);
    cr_expect_float_eq(v1, 0.0, 1e-12);
    cr_expect_float_eq(f1, 15.0, 1e-12);
    cr_expect(fabs(r1) < 0.05 * vmax, "guard: the hinge stopped (%.4f rad/s)", r1);
    cr_expect_float_eq(v0, 0.1 * vmax, 1e-9);
    cr_expect_float_eq(f0, 3.0, 1e-12);
    cr_expect(fabs(r0 - 0.1 * vmax) < 0.02 * vmax, "no guard: new speed (%.4f)", r0);
}

/* Turning the wrong way also trips it; M-TRAN brakes at 8 N m. */
Test(ussr_quirks, overshoot_guard_wrong_way_mtran_8_nm)
{
    rb_model *m = load(one_mtran);
    ph_profile on = prof("ussr-mtran+guard");
    ph_world *w = tp_world(m, &on);
    tp_run(w, 0.5);
    ph_world_set_command(w, 0, 0, PH_MODE_VELOCITY, 1.0);
    tp_run(w, 0.2);
    ph_world_set_command(w, 0, 0, PH_MODE_VELOCITY, -1.0);
    ph_world_step(w, 1);
    dJointID h = w->mod[0].hinge[0];
    cr_expect_float_eq(dJointGetHingeParam(h, dParamVel), 0.0, 1e-12);
    cr_expect_float_eq(dJointGetHingeParam(h, dParamFMax), 8.0, 1e-12);
    ph_world_step(w, 3); /* stopped: the command goes through again */
    cr_expect_float_eq(dJointGetHingeParam(h, dParamVel), -1.0, 1e-12);
    cr_expect_float_eq(dJointGetHingeParam(h, dParamFMax), 8.0, 1e-12);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Bang-bang: a limited joint at its set-point keeps getting full speed one
 * way or the other (no dead band), and stays within a step's travel of the
 * target; the P law slows down and brakes inside its band. */
static void hold_setpoint(const char *yaml, const ph_profile *p, int joint,
                          double *min_speed, double *worst_err)
{
    rb_model *m = load(yaml);
    ph_world *w = tp_world(m, p);
    tp_run(w, 0.5);
    double target = 30 * DEG;
    ph_world_set_command(w, 0, joint, PH_MODE_POSITION, target);
    tp_run(w, 2.0);
    *min_speed = 1e9;
    *worst_err = 0;
    for (int i = 0; i < 200; i++) {
        ph_world_step(w, 1);
        double v = fabs(dJointGetHingeParam(w->mod[0].hinge[joint], dParamVel));
        double e = fabs(ph_world_joint_angle(w, 0, joint) - target);
        *min_speed = v < *min_speed ? v : *min_speed;
        *worst_err = e > *worst_err ? e : *worst_err;
    }
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(ussr_quirks, bang_bang_setpoints_atron_limited)
{
    ph_profile on = prof("ussr+bangbang"), off = prof("ussr");
    double s1, e1, s0, e0, vmax = mt_get(MT_ATRON_LIMITED)->joint[0].max_vel;
    hold_setpoint(one_limited, &on, 0, &s1, &e1);
    hold_setpoint(one_limited, &off, 0, &s0, &e0);
    cr_log_info("ATRON-limited at 30 deg, 2 s: bang-bang min |speed| %.3f rad/s, "
                "error <= %.2f deg; P law %.3f, %.2f deg", s1, e1 / DEG, s0, e0 / DEG);
    cr_expect_float_eq(s1, vmax, 1e-9, "bang-bang always commands full speed");
    cr_expect_lt(e1, 2 * vmax * 0.01 + 0.2 * DEG, "bang-bang stays at the target");
    cr_expect_float_eq(s0, 0.0, 1e-12, "P law brakes in its band");
}

Test(ussr_quirks, bang_bang_setpoints_mtran)
{
    ph_profile on = prof("ussr-mtran+bangbang"), off = prof("ussr-mtran");
    double s1, e1, s0, e0, vmax = mt_get(MT_MTRAN)->joint[1].max_vel;
    hold_setpoint(one_mtran, &on, 1, &s1, &e1);
    hold_setpoint(one_mtran, &off, 1, &s0, &e0);
    cr_log_info("M-TRAN joint 1 at 30 deg: bang-bang min |speed| %.3f, error <= %.2f deg; "
                "P law %.3f, %.2f deg", s1, e1 / DEG, s0, e0 / DEG);
    cr_expect_float_eq(s1, vmax, 1e-9);
    cr_expect_lt(e1, 2 * vmax * 0.005 + 0.2 * DEG);
    cr_expect_lt(s0, vmax * 0.5);
}

/* Endless ATRON joints keep the P law (USSR's rotateToDegree PID) even with
 * the bang-bang switch on: it is for joint-limited set-points only. */
Test(ussr_quirks, bang_bang_leaves_endless_joints)
{
    ph_profile on = prof("ussr+bangbang");
    double s, e;
    hold_setpoint(one_atron, &on, 0, &s, &e);
    cr_expect_float_eq(s, 0.0, 1e-12, "endless joint braked in its band");
}

/* Quickstep for M-TRAN is the solver switch. */
Test(ussr_quirks, mtran_quickstep_profiles_use_quickstep)
{
    cr_expect_eq(prof("ussr-mtran+quickstep").exact_solver, 0);
    cr_expect_eq(prof("ussr-mtran-asran").exact_solver, 0);
    cr_expect_eq(prof("ussr-mtran").exact_solver, 1);
}

/* ---- M-TRAN robots rest on the parts Fig. 1 shows on the ground --------- */

/* Lowest point of one part (all its shapes' hull vertices), m. */
static double part_low(const ph_world *w, int mod, int part)
{
    const rb_model *m = ph_world_model(w);
    const mt_part *pt = &mt_get(m->mod[mod].type)->part[part];
    double pos[3], R[9], low = 1e9;
    ph_world_part_pose(w, mod, part, pos, R);
    for (int s = 0; s < pt->n_shape; s++) {
        const mt_poly *pl = &m->poly[m->mod[mod].type][part][s];
        for (int k = 0; k < pl->n_pts; k++) {
            double q[3];
            sh_m3_mulv(q, R, &pl->pts[3 * k]);
            low = fmin(low, q[1] + pos[1]);
        }
    }
    return low;
}

/* `ground` lists "module.part" on the floor (parts 0 north, 1 link, 2
 * south); every other part must be clear of it. */
static void rests_on(const char *file, const char *profile, const char *const *ground)
{
    rb_model *m = tp_load(file);
    ph_profile p = prof(profile);
    ph_world *w = tp_world(m, &p);
    tp_run(w, m->settle + 2.0);
    cr_expect_eq(ph_world_health(w), 0, "%s %s: health %d", file, profile,
                 ph_world_health(w));
    char line[1024] = "";
    for (int i = 0; i < m->n_mod; i++)
        for (int k = 0; k < 3; k++) {
            char name[64];
            snprintf(name, sizeof name, "%s.%d", m->mod[i].name, k);
            int want = 0;
            for (const char *const *g = ground; *g; g++)
                want |= strcmp(*g, name) == 0;
            double low = part_low(w, i, k);
            size_t n = strlen(line);
            snprintf(line + n, sizeof line - n, " %s:%.0f", name, low * 1000);
            if (want)
                cr_expect_lt(low, 0.003, "%s %s: %s should be on the ground, "
                             "lowest point %.1f mm", file, profile, name, low * 1000);
            else if (k != 1) /* a link is inside its blocks' envelope */
                cr_expect_gt(low, 0.008, "%s %s: %s should be off the ground, "
                             "lowest point %.1f mm", file, profile, name, low * 1000);
        }
    cr_log_info("%s %s: lowest point per part, mm:%s", file, profile, line);
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Fig. 1: the walker stands on its four legs' end blocks, its ring in the
 * air; the mini walker's ring rests on one block per module (the blocks
 * bent down by the (-45, +45) pose); the caterpillar lies on all its
 * blocks. Under our default and USSR's settings. */
Test(robots, mtran_robots_rest_on_their_fig1_parts, .timeout = 300)
{
    static const char *const walker[] = {"x2.2", "y2.2", "z2.0", "o2.0", NULL};
    static const char *const mini[] = {"x1.2", "y1.2", "z1.0", "o1.0", NULL};
    static const char *const cat[] = {"c0.0", "c0.2", "c1.0", "c1.2", "c2.0", "c2.2",
                                      "c3.0", "c3.2", "c4.0", "c4.2", "c5.0", "c5.2",
                                      NULL};
    static const char *const profiles[] = {"ussr-mtran", "ussr-mtran-asran"};
    for (int i = 0; i < 2; i++) {
        rests_on("robots/mtran-walker.yaml", profiles[i], walker);
        rests_on("robots/mtran-mini-walker.yaml", profiles[i], mini);
        rests_on("robots/mtran-caterpillar.yaml", profiles[i], cat);
    }
}

/* The convention itself: pose (-30, +30) bends the two blocks mirror-
 * symmetrically (their outer faces turn to the same side, 60 deg apart);
 * (+30, +30) leaves them parallel. Zero gravity, one module. */
static double block_angle_deg(double a0, double a1)
{
    rb_model *m = load(one_mtran);
    ph_profile p = prof("ussr-mtran");
    p.gravity = 0;
    ph_world *w = tp_world(m, &p);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, a0 * DEG);
    ph_world_set_command(w, 0, 1, PH_MODE_POSITION, a1 * DEG);
    tp_run(w, 2.0);
    double pos[3], Rn[9], Rs[9];
    ph_world_part_pose(w, 0, 0, pos, Rn);
    ph_world_part_pose(w, 0, 2, pos, Rs);
    /* outer face normals: north -x, south +x, in world */
    double nn[3] = {-Rn[0], -Rn[3], -Rn[6]}, ns[3] = {Rs[0], Rs[3], Rs[6]};
    double c = nn[0] * ns[0] + nn[1] * ns[1] + nn[2] * ns[2];
    ph_world_destroy(w);
    rb_model_free(m);
    return acos(sh_clamp(c, -1, 1)) / DEG; /* 180 = straight, parallel */
}

Test(actuators, mtran_pose_offsets_bend_mirror_symmetrically)
{
    double sym = block_angle_deg(-30, 30), par = block_angle_deg(30, 30);
    cr_log_info("angle between the outer faces: pose (-30, 30) %.1f deg, (30, 30) %.1f deg",
                sym, par);
    cr_expect(fabs(sym - 120) < 1.5, "(-30, 30): faces 120 deg apart, got %.1f", sym);
    cr_expect(fabs(par - 180) < 1.5, "(30, 30): faces parallel, got %.1f", par);
}
