/* Every robot file of the paper: it validates, rests 10 s in its pose with
 * the centre of mass moving < 1 cm, stays healthy (no NaN, no exploding
 * velocities, not fallen), and reaches its pose. */
#include <criterion/criterion.h>
#include <glob.h>
#include <math.h>

#include "app/ap_run.h"
#include "common/sh_math.h"
#include "tp_util.h"

static void rest_one(const char *file)
{
    rb_model *m = tp_load(file);
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    ph_world *w = tp_world(m, p);
    tp_run(w, m->settle);
    double c0[3], c1[3], worst = 0;
    ph_world_com(w, c0);
    for (int i = 0; i < 100; i++) {
        tp_run(w, 0.1);
        ph_world_com(w, c1);
        double d = sh_v3_dist(c0, c1);
        worst = d > worst ? d : worst;
        cr_assert_eq(ph_world_health(w), 0, "%s: health %d at %.1f s", file,
                     ph_world_health(w), ph_world_time(w));
    }
    double pose_err = 0;
    for (int i = 0; i < m->n_mod; i++)
        for (int j = 0; j < mt_get(m->mod[i].type)->n_joint; j++) {
            double e = fabs(ph_world_joint_angle(w, i, j) - m->mod[i].pose[j]);
            pose_err = e > pose_err ? e : pose_err;
        }
    cr_log_info("%-36s %s: COM moved %.2f mm in 10 s, pose error %.2f deg",
                file, p->name, worst * 1000, pose_err * 180 / SH_PI);
    cr_expect(worst < 0.01, "%s: COM moved %.2f mm", file, worst * 1000);
    cr_expect(pose_err < 2 * SH_PI / 180, "%s: pose off by %.2f deg", file,
              pose_err * 180 / SH_PI);
    ph_world_destroy(w);
    rb_model_free(m);
}

Test(robots, every_robot_rests_10s)
{
    glob_t g;
    cr_assert_eq(glob("robots/*.yaml", 0, NULL, &g), 0, "run from the repo root");
    cr_assert_geq(g.gl_pathc, 18, "expected every paper robot in robots/");
    for (size_t i = 0; i < g.gl_pathc; i++)
        rest_one(g.gl_pathv[i]);
    globfree(&g);
}

Test(robots, module_counts_match_paper)
{
    static const struct { const char *file; int n; } want[] = {
        {"robots/atron-crawler.yaml", 8},       {"robots/atron-quadruped.yaml", 8},
        {"robots/atron-snake7.yaml", 7},        {"robots/atron-millipede2.yaml", 10},
        {"robots/atron-millipede3.yaml", 15},   {"robots/atron-quadrupedal-gt.yaml", 8},
        {"robots/atron-millipede-L04.yaml", 10}, {"robots/atron-millipede-L24.yaml", 60},
        {"robots/atron-millipede-L36.yaml", 90}, {"robots/mtran-caterpillar.yaml", 6},
        {"robots/mtran-mini-walker.yaml", 4},   {"robots/mtran-walker.yaml", 8},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        rb_model *m = tp_load(want[i].file);
        cr_expect_eq(m->n_mod, want[i].n, "%s has %d modules", want[i].file,
                     m->n_mod);
        rb_model_free(m);
    }
}

/* How far (deg) a part's up axis has turned since the world was built,
 * when the part's rotation was R0. */
static double part_tilt_deg(const ph_world *w, int mod, int part,
                            const double R0[9])
{
    double pos[3], R[9];
    ph_world_part_pose(w, mod, part, pos, R);
    /* y component of the built up axis now: row 1 of R R0^T */
    double y = R[3] * R0[3] + R[4] * R0[4] + R[5] * R0[5];
    return acos(sh_clamp(y, -1, 1)) * 180 / SH_PI;
}

/* Two M-TRAN modules stacked upright; the lower one folds both joints
 * 90 deg, so the tower collapses onto its side (4 of its 6 parts turn
 * 111 deg). health must say fallen, and the COM must really have dropped.
 * Folding one joint only leaves it leaning at 55 deg: not fallen. */
Test(robots, detects_fallen_robot)
{
    sh_err err;
    rb_model *m = tp_load_text(
        "name: tower\nmodules:\n"
        "  - {name: a, type: mtran, pos: [0, 0, 0], rot: [[z, 90]]}\n"
        "  - {name: b, type: mtran, pos: [0, 2, 0], rot: [[z, 90]]}\n"
        "connections:\n  - [b.0, a.3]\n", &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    double R0[2][3][9], pos[3];
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++)
            ph_world_part_pose(w, i, k, pos, R0[i][k]);
    tp_run(w, 1.0);
    double c0[3], c1[3];
    ph_world_com(w, c0);
    cr_expect_eq(ph_world_health(w), 0, "standing tower flagged");
    /* (-90, +90): both blocks fold to the same side (USSR's convention) */
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, -SH_PI / 2);
    ph_world_set_command(w, 0, 1, PH_MODE_POSITION, SH_PI / 2);
    tp_run(w, 3.0);
    ph_world_com(w, c1);
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++)
            cr_log_info("tower: module %d part %d tilted %.1f deg", i, k,
                        part_tilt_deg(w, i, k, R0[i][k]));
    cr_log_info("tower: COM height %.1f -> %.1f mm, health %d", c0[1] * 1000,
                c1[1] * 1000, ph_world_health(w));
    cr_assert(c0[1] - c1[1] > 0.05, "setup: the tower did not fall");
    cr_expect(ph_world_health(w) & PH_HEALTH_FALLEN, "fallen tower not flagged");
    ph_world_destroy(w);
    rb_model_free(m);
}

/* The paper's self-reconfiguration script (ussr-models.md section 4) on the
 * crawler: IDs 1, 2, 6, 7 turn 90 deg, IDs 4, 5 turn 180 deg, then every
 * module connects all its male connectors. On our lattice model this finds
 * no new female in range (robots/README.md, "The quadruped"), in either
 * turning sense; it also exercises connect-all on a whole robot. */
Test(robots, crawler_reconfiguration_script_adds_no_connection)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml");
    for (int sense = -1; sense <= 1; sense += 2) {
        ph_world *w = tp_world(m, ph_profile_find("ussr"));
        tp_run(w, 1.0);
        static const int turn90[] = {1, 2, 6, 7}, turn180[] = {4, 5};
        for (int i = 0; i < 4; i++)
            ph_world_set_command(w, turn90[i], 0, PH_MODE_POSITION,
                                 sense * SH_PI / 2);
        for (int i = 0; i < 2; i++)
            ph_world_set_command(w, turn180[i], 0, PH_MODE_POSITION, SH_PI);
        tp_run(w, 10.0);
        sh_err err;
        int tried = 0;
        for (int i = 0; i < m->n_mod; i++)
            for (int c = 0; c < 8; c += 2)
                tried += ph_world_connect(w, i, c, &err) == 0;
        tp_run(w, MT_CONNECT_TIME + 0.5);
        cr_log_info("reconfiguration script, sense %+d: %d connects tried, %d "
                    "connections (crawler has %d)", sense, tried,
                    ph_world_n_connections(w), m->n_link);
        cr_expect_eq(tried, 4 * m->n_mod - m->n_link);
        cr_expect_eq(ph_world_n_connections(w), m->n_link);
        cr_expect_eq(ph_world_health(w) & ~PH_HEALTH_FALLEN, 0);
        ph_world_destroy(w);
    }
    rb_model_free(m);
}

/* A caterpillar rearing its head is not a fall: only the robot's mean up
 * axis counts, not its heaviest or first body. */
Test(robots, caterpillar_rearing_its_head_has_not_fallen)
{
    rb_model *m = tp_load("robots/mtran-caterpillar.yaml");
    ph_world *w = tp_world(m, ph_profile_find("ussr-mtran"));
    double R0[9], pos[3];
    ph_world_part_pose(w, 0, 0, pos, R0);
    tp_run(w, m->settle);
    ph_world_set_command(w, 0, 0, PH_MODE_POSITION, SH_PI / 2);
    tp_run(w, 3.0);
    double head = part_tilt_deg(w, 0, 0, R0);
    cr_log_info("caterpillar: head block tilted %.1f deg, health %d", head,
                ph_world_health(w));
    cr_assert(head > 60, "setup: the head did not rear (%.1f deg)", head);
    cr_expect_eq(ph_world_health(w), 0, "a rearing caterpillar flagged");
    ph_world_destroy(w);
    rb_model_free(m);
}

/* Over-speed glitches in `seconds` of random set-points on the walker
 * (after settling); *health gets the health bits seen on the way. */
static int random_walker_glitches(const rb_model *m, const gt_gait *g,
                                  const ph_profile *p, uint64_t seed,
                                  double seconds, int *health)
{
    ph_world *w = tp_world(m, p);
    tp_run(w, m->settle);
    gt_run run;
    gt_run_init(&run, g, seed);
    int check = (int)lround(0.1 / p->dt);
    long n = lround(seconds / p->dt);
    *health = 0;
    for (long i = 0; i < n; i++) {
        if (i % check == 0)
            *health |= ph_world_health(w);
        gt_apply(g, &run, w, (double)i * p->dt);
        ph_world_step(w, 1);
    }
    int glitches = ph_world_glitches(w);
    ph_world_destroy(w);
    return glitches;
}

/* The walker's ring is a closed loop of eight hinges, and random set-points
 * (the Fig. 6 baseline) make them disagree. With the old (parallel-block)
 * pose convention and joint CFM 1e-4 the exact solver's LCP degenerated
 * and threw a block into a short spin (a glitch: seeds 2 and 5 of 1-6,
 * 300 s each; sim_host/README.md, "Solver glitches" and "Closed loops"),
 * and ussr-mtran's 1e-3 had none. With USSR's convention seed 5 glitches
 * with neither. This keeps the run clean under ussr-mtran and under USSR's
 * own settings (quickstep, USSR masses, joint CFM 1e-4): no glitch, and
 * neither may break the run. */
Test(robots, walker_random_setpoints_run_clean, .timeout = 900)
{
    rb_model *m = tp_load("robots/mtran-walker.yaml");
    sh_err err;
    gt_gait *g = gt_gait_load("robots/gaits/random-setpoints.yaml", m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    int h, h_asran;
    int n = random_walker_glitches(m, g, ph_profile_find("ussr-mtran"), 5, 300, &h);
    int n_asran = random_walker_glitches(m, g, ph_profile_find("ussr-mtran-asran"),
                                         5, 300, &h_asran);
    cr_log_info("walker, random set-points, seed 5, 300 s: glitches with "
                "ussr-mtran: %d, ussr-mtran-asran: %d", n, n_asran);
    cr_expect_eq(n, 0);
    cr_expect_eq(n_asran, 0);
    cr_expect_eq((h | h_asran) & PH_HEALTH_FAILED, 0, "health %d, %d", h, h_asran);
    gt_gait_free(g);
    rb_model_free(m);
}
