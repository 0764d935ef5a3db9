/* The robot file's range checks (robots/README.md) at both ends and on
 * both signs: the value on the boundary loads, the next one past it is
 * refused with a message naming the key. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <string.h>

#include "tp_util.h"

/* A robot of one module of `type` with `extra` inside its module entry and
 * `tail` after the modules list; whether it loads, and the message. */
static bool loads(const char *type, const char *extra, const char *tail, char *msg, size_t len)
{
    char text[1024];
    snprintf(text, sizeof text, "name: r\nmodules:\n  - {name: a, type: %s, pos: [0, 0, 0]%s}\n%s", type,
             extra, tail);
    sh_err err = {0};
    rb_model *m = tp_load_text(text, &err, NULL, 0);
    snprintf(msg, len, "%s", m ? "" : err.msg);
    if (m)
        rb_model_free(m);
    return m != NULL;
}

/* `fmt` with the value put in, or `fmt` as it is when it takes none (a
 * double passed for no conversion, or for "", is undefined). */
static void put_value(char *out, size_t len, const char *fmt, double v)
{
    if (strchr(fmt, '%'))
        snprintf(out, len, fmt, v);
    else
        snprintf(out, len, "%s", fmt);
}

static void expect_range(const char *type, const char *fmt, const char *tail_fmt, const double *ok, int n_ok,
                         const double *bad, int n_bad, const char *word)
{
    char extra[256], tail[256], msg[1024];
    for (int i = 0; i < n_ok + n_bad; i++) {
        double v = i < n_ok ? ok[i] : bad[i - n_ok];
        put_value(extra, sizeof extra, fmt, v);
        put_value(tail, sizeof tail, tail_fmt, v);
        bool got = loads(type, extra, tail, msg, sizeof msg);
        if (i < n_ok)
            cr_expect(got, "%s%s = %.9g must load: %s", extra, tail, v, msg);
        else {
            cr_expect(!got, "%s%s = %.9g must be refused", extra, tail, v);
            cr_expect(strstr(msg, word), "%.9g: the message names %s: %s", v, word, msg);
        }
    }
}

Test(robot_ranges, rotation_angles_within_a_turn_either_way)
{
    const double ok[] = {360, -360, 0}, bad[] = {360.001, -360.001};
    expect_range("atron", ", rot: [[x, %.9g]]", "", ok, 3, bad, 2, "out of range");
}

Test(robot_ranges, rotation_axes_are_x_y_z)
{
    char msg[1024];
    cr_expect(loads("atron", ", rot: [[x, 90]]", "", msg, sizeof msg), "%s", msg);
    cr_expect(loads("atron", ", rot: [[z, 90]]", "", msg, sizeof msg), "%s", msg);
    cr_expect(!loads("atron", ", rot: [[w, 90]]", "", msg, sizeof msg));
    cr_expect(strstr(msg, "unknown rotation axis"), "%s", msg);
    cr_expect(!loads("atron", ", rot: [['{', 90]]", "", msg, sizeof msg), "the character after z");
}

Test(robot_ranges, positions_within_the_lattice_bound_either_way)
{
    const double vals[] = {10000, -10000, 10000.5, -10000.5};
    for (int i = 0; i < 4; i++) {
        char text[512];
        snprintf(text, sizeof text, "name: r\nmodules:\n  - {name: a, type: atron, pos: [%.9g, 0, %.9g]}\n",
                 vals[i], -vals[i]);
        sh_err err = {0};
        rb_model *m = tp_load_text(text, &err, NULL, 0);
        if (i < 2)
            cr_expect(m, "pos %.9g loads: %s", vals[i], err.msg);
        else {
            cr_expect(!m, "pos %.9g is refused", vals[i]);
            cr_expect(strstr(err.msg, "pos") && strstr(err.msg, "out of range"), "%s", err.msg);
        }
        if (m)
            rb_model_free(m);
    }
}

Test(robot_ranges, limited_joint_poses_within_the_limits_either_way)
{
    const double ok[] = {90, -90, 0}, bad[] = {90.01, -90.01};
    expect_range("mtran", ", pose: [%.9g, 0]", "", ok, 3, bad, 2, "outside the joint limits");
    expect_range("mtran", ", pose: [0, %.9g]", "", ok, 3, bad, 2, "outside the joint limits");
}

Test(robot_ranges, endless_joint_poses_within_a_turn_either_way)
{
    const double ok[] = {360, -360}, bad[] = {360.01, -360.01};
    expect_range("atron", ", pose: [%.9g]", "", ok, 2, bad, 2, "out of range");
}

Test(robot_ranges, settle_from_0_to_60_s)
{
    const double ok[] = {0, 60}, bad[] = {-0.001, 60.001};
    expect_range("atron", "", "parameters: {settle: %.9g}\n", ok, 2, bad, 2, "settle");
}

Test(robot_ranges, lattice_above_0_up_to_1_m)
{
    const double ok[] = {1, 0.001}, bad[] = {0, -0.08, 1.001};
    expect_range("atron", "", "lattice: %.9g\n", ok, 2, bad, 3, "lattice");
}

Test(robot_ranges, fall_sampling_period_above_0_up_to_an_hour)
{
    const double ok[] = {3600, 0.001}, bad[] = {0, -0.5, 3600.01};
    expect_range("mtran", "", "falls: {module: a, below_m: 0.05, every: %.9g, more_than: 3}\n", ok, 2, bad,
                 3, "out of range");
}

Test(robot_ranges, fall_count_limit_from_0)
{
    const double ok[] = {0, 1, 1000}, bad[] = {-1, -100};
    expect_range("mtran", "", "falls: {module: a, below_m: 0.05, every: 0.5, more_than: %.0f}\n", ok, 3,
                 bad, 2, "out of range");
}

Test(robot_ranges, names_up_to_31_characters)
{
    char text[256], name[64];
    for (int len = 30; len <= 33; len++) {
        memset(name, 'm', (size_t)len);
        name[len] = 0;
        snprintf(text, sizeof text, "name: r\nmodules:\n  - {name: %s, type: atron, pos: [0, 0, 0]}\n", name);
        sh_err err = {0};
        rb_model *m = tp_load_text(text, &err, NULL, 0);
        if (len < 32)
            cr_expect(m, "a name of %d characters loads: %s", len, err.msg);
        else
            cr_expect(!m, "a name of %d characters is refused", len);
        if (m)
            rb_model_free(m);
    }
}

/* A connector's gender is its own module type's (ATRON: even index male;
 * M-TRAN: 0-2 male, 3-5 female), so a link between an ATRON and an M-TRAN
 * module takes each end's gender from its own table. */
Test(robot_ranges, each_end_of_a_link_has_its_own_types_gender)
{
    const char *cases[][2] = {
        {"[a.1, b.4]", "joins two female connectors"}, /* ATRON 1 female, M-TRAN 4 female */
        {"[a.0, b.1]", "joins two male connectors"},   /* ATRON 0 male, M-TRAN 1 male */
        {"[b.4, a.1]", "joins two female connectors"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "name: mixed\nmodules:\n  - {name: a, type: atron, pos: [0, 0, 0]}\n"
                 "  - {name: b, type: mtran, pos: [0, 0, 3]}\nconnections:\n  - %s\n", cases[i][0]);
        sh_err err = {0};
        rb_model *m = tp_load_text(text, &err, NULL, 0);
        cr_expect_null(m, "%s loads", cases[i][0]);
        cr_expect(strstr(err.msg, cases[i][1]), "%s: %s", cases[i][0], err.msg);
        if (m)
            rb_model_free(m);
    }
}

/* A file without its modules list is faulted at its first line (sh_err:
 * FILE:LINE: message), where the list belongs. */
Test(robot_ranges, a_missing_modules_list_is_reported_at_line_1)
{
    char path[256], want[300];
    sh_err err = {0};
    rb_model *m = tp_load_text("name: empty\ndescription: no modules\n", &err, path, sizeof path);
    cr_assert_null(m);
    snprintf(want, sizeof want, "%s:1: no 'modules' list", path);
    cr_expect(strstr(err.msg, want), "want \"%s\" in \"%s\"", want, err.msg);
}
