/* Robot-file validation: every bad input gets "file:line: what (fix: ...)"
 * and no model; plus the shape polytopes are closed convex hulls. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gait/gt_gait.h"
#include "module/mt_poly.h"
#include "tp_util.h"

#define PAIR_HEAD "name: t\nmodules:\n" \
    "  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}\n"
#define PAIR_B "  - {name: b, type: atron, pos: [1, 0, -1], rot: [[z, 135]]}\n"

/* Loads text that must fail at `line` with a message containing `what`. */
static void expect_error(const char *yaml, int line, const char *what)
{
    sh_err err;
    char path[64], want[96];
    rb_model *m = tp_load_text(yaml, &err, path, sizeof path);
    cr_assert_null(m, "accepted a bad file, wanted '%s'", what);
    snprintf(want, sizeof want, "%s:%d: ", path, line);
    cr_expect(strncmp(err.msg, want, strlen(want)) == 0, "no '%s' in: %s", want,
              err.msg);
    cr_expect(strstr(err.msg, what) != NULL, "no '%s' in: %s", what, err.msg);
    cr_expect(strstr(err.msg, "(fix: ") != NULL, "no fix in: %s", err.msg);
}

Test(model, good_pair_loads)
{
    sh_err err;
    rb_model *m = tp_load_text(PAIR_HEAD PAIR_B "connections:\n  - [a.7, b.4]\n",
                               &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    cr_expect_eq(m->link[0].mod[0], 1, "male end (b.4) must come first");
    rb_model_free(m);
}

Test(model, unknown_type) {
    expect_error("name: t\nmodules:\n  - {name: a, type: atrn, pos: [0, 0, 0]}\n",
                 3, "unknown module type 'atrn'");
}
Test(model, bad_connector_index) {
    expect_error(PAIR_HEAD PAIR_B "connections:\n  - [a.9, b.4]\n", 6,
                 "has no connector 9");
}
Test(model, wrong_gender) {
    expect_error(PAIR_HEAD PAIR_B "connections:\n  - [a.6, b.4]\n", 6,
                 "two male connectors");
}
Test(model, connectors_too_far_apart) {
    expect_error(PAIR_HEAD PAIR_B "connections:\n  - [a.7, b.0]\n", 6,
                 "80.0 mm apart, more than 6 mm; b.4 faces a.7 (fix: connect a.7 to b.4");
}
Test(model, overlapping_modules) {
    expect_error(PAIR_HEAD "  - {name: b, type: atron, pos: [0.5, 0, 0]}\n", 4,
                 "overlap by");
}
Test(model, not_one_piece) {
    expect_error(PAIR_HEAD PAIR_B, 4, "not connected");
}
Test(model, pose_outside_limits) {
    expect_error("name: t\nmodules:\n  - {name: a, type: atron-limited, pos: "
                 "[0, 0, 0], pose: [120]}\n", 3, "outside the joint limits");
}
Test(model, yaml_syntax) {
    expect_error("name: t\nmodules: [\n  - {name: a\n", 3, "YAML syntax error");
}
Test(model, unknown_key) {
    expect_error("name: t\nmodules:\n  - {name: a, type: atron, pos: [0, 0, 0],"
                 " colour: red}\n", 3, "unknown key 'colour'");
}
Test(model, duplicate_name) {
    expect_error(PAIR_HEAD "  - {name: a, type: atron, pos: [1, 0, -1]}\n", 4,
                 "duplicate module name");
}
Test(model, missing_pos) {
    expect_error("name: t\nmodules:\n  - {name: a, type: atron}\n", 3,
                 "needs name, type and pos");
}

static void expect_gait_error(const char *robot, const char *gait, int line,
                              const char *what)
{
    rb_model *m = tp_load(robot);
    char path[] = "/tmp/tp_gaitXXXXXX";
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    fputs(gait, f);
    fclose(f);
    sh_err err;
    gt_gait *g = gt_gait_load(path, m, &err);
    unlink(path);
    cr_expect_null(g, "accepted a bad gait");
    char want[64];
    snprintf(want, sizeof want, "%s:%d: ", path, line);
    cr_expect(strncmp(err.msg, want, strlen(want)) == 0, "%s", err.msg);
    cr_expect(strstr(err.msg, what) != NULL, "no '%s' in: %s", what, err.msg);
    gt_gait_free(g);
    rb_model_free(m);
}

Test(model, gait_errors)
{
    expect_gait_error("robots/atron-snake7.yaml",
                      "entries:\n  - {modules: \"leg*\", position_deg: 0}\n", 2,
                      "matches no module");
    expect_gait_error("robots/atron-snake7.yaml",
                      "entries:\n  - {modules: s0, table_deg: [0, 120]}\n", 2,
                      "outside [-90, 90]");
    expect_gait_error("robots/atron-snake7.yaml",
                      "entries:\n  - {modules: s0, random: [stop, jump]}\n", 2,
                      "unknown action 'jump'");
}

/* Every point lies inside every face plane, and each plane holds its face. */
static void check_poly(const mt_shape *s)
{
    mt_poly p;
    mt_poly_build(s, &p);
    int at = 0;
    for (int f = 0; f < p.n_faces; f++) {
        const double *pl = &p.planes[4 * f];
        for (int i = 0; i < p.n_pts; i++) {
            const double *q = &p.pts[3 * i];
            double d = pl[0] * q[0] + pl[1] * q[1] + pl[2] * q[2] - pl[3];
            cr_assert(d < 1e-9, "point %d outside face %d by %g", i, f, d);
        }
        for (unsigned k = 0; k < p.polys[at]; k++) {
            const double *q = &p.pts[3 * p.polys[at + 1 + k]];
            double d = pl[0] * q[0] + pl[1] * q[1] + pl[2] * q[2] - pl[3];
            cr_assert(d > -1e-9, "face %d not planar (%g)", f, d);
        }
        at += 1 + (int)p.polys[at];
    }
}

Test(model, shapes_are_convex_hulls)
{
    for (int t = 0; t < MT_COUNT; t++) {
        const mt_type *ty = mt_get((mt_id)t);
        for (int p = 0; p < ty->n_part; p++)
            for (int s = 0; s < ty->part[p].n_shape; s++)
                check_poly(&ty->part[p].shape[s]);
    }
}

/* A robot's own mass (rb_model.h): 0.8 kg an ATRON module (two 0.4 kg
 * hemispheres), 0.42 kg an M-TRAN III module (two 0.2 kg blocks, a 0.02 kg
 * link), as sim_host/README.md gives them. */
Test(model, mass_is_the_modules_documented_masses)
{
    struct { const char *file; double per_module; } robots[] = {
        {"robots/atron-crawler.yaml", 0.8}, {"robots/mtran-walker.yaml", 0.42},
        {"robots/mtran-caterpillar.yaml", 0.42}};
    for (size_t i = 0; i < sizeof robots / sizeof robots[0]; i++) {
        rb_model *m = tp_load(robots[i].file);
        cr_assert_gt(m->n_mod, 0);
        cr_expect_float_eq(rb_model_mass(m), m->n_mod * robots[i].per_module, 1e-9, "%s: %g kg, %d modules",
                           robots[i].file, rb_model_mass(m), m->n_mod);
        rb_model_free(m);
    }
}
