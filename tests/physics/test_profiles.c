/* The profile file (sim_host/physics/profiles.yaml): the built-in one
 * parses into the profiles the experiments use, and a broken one is refused
 * with the line and the field at fault. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <string.h>

#include "physics/ph_profile.h"

/* The smallest valid file: one base with every field, one profile. */
#define BASE                                                                   \
    "bases:\n"                                                                 \
    "  b:\n"                                                                   \
    "    robots: atron\n"                                                      \
    "    dt: 0.01\n"                                                           \
    "    gravity: 9.82\n"                                                      \
    "    erp: 0.8\n"                                                           \
    "    cfm: 1e-4\n"                                                          \
    "    joint_cfm: 1e-4\n"                                                    \
    "    solver: quickstep\n"                                                  \
    "    iterations: 15\n"                                                     \
    "    hemispheres: hull\n"                                                  \
    "    latches: merged\n"                                                    \
    "    surface_layer: 0.001\n"                                               \
    "    linear_damping: 0.5\n"                                                \
    "    mu_ground: {atron: 1, atron-limited: 1, mtran: 100}\n"                \
    "    mu_module: 0.002\n"                                                   \
    "    max_contacts: 8\n"                                                    \
    "    contact_spread: false\n"                                              \
    "    space: hash\n"                                                        \
    "    explode_speed: 20\n"                                                  \
    "    guard_torque: {atron: 0, atron-limited: 0, mtran: 0}\n"               \
    "    bang_bang: false\n"                                                   \
    "    box_inertia: false\n"                                                 \
    "    mtran_masses: false\n"
#define DEFAULTS "defaults: {atron: p, atron-limited: p, mtran: m}\n"
#define MTRAN "  m: {from: b, robots: mtran}\n"

static ph_profile_set set;

static const char *refused(const char *text)
{
    static sh_err err;
    cr_assert_neq(ph_profile_set_parse(&set, "t.yaml", text, &err), 0, "accepted:\n%s", text);
    return err.msg;
}

Test(profiles, the_built_in_file_has_the_experiments_profiles)
{
    const ph_profile *a = ph_profile_default(MT_ATRON), *m = ph_profile_default(MT_MTRAN);
    cr_assert_str_eq(a->name, "ussr-asran");
    cr_assert_str_eq(ph_profile_default(MT_ATRON_LIMITED)->name, "ussr-asran");
    cr_assert_str_eq(m->name, "ussr-mtran-asran");
    /* as USSR ran them (sim_host/README.md, "USSR as it ran") */
    cr_expect(a->dt == 0.01 && a->iterations == 15 && a->linear_damping == 0.5);
    cr_expect(a->guard_torque[MT_ATRON] == 15 && a->bang_bang && a->box_inertia);
    cr_expect(a->max_contacts == 8 && a->space == PH_SPACE_SPHERES && !a->mtran);
    cr_expect_eq(m->space, PH_SPACE_HASH);
    cr_expect_eq(ph_profile_find("ussr-asran-hash")->space, PH_SPACE_HASH);
    cr_expect(m->mtran && m->dt == 0.005 && !m->exact_solver && m->mtran_masses);
    cr_expect(m->joint_cfm == 1e-4 && m->guard_torque[MT_MTRAN] == 8);
    cr_expect_eq(ph_profile_find("ussr")->space, PH_SPACE_SAP);
    cr_expect_eq(ph_profile_find("ussr-asran+contacts50")->max_contacts, 50);
    cr_expect_eq(ph_profile_find("ussr-mtran")->exact_solver, 1);
    cr_expect_null(ph_profile_find("atron-ussr"), "a base is not a profile");
}

Test(profiles, a_profile_takes_its_base_and_changes_what_it_names)
{
    sh_err err;
    cr_assert_eq(ph_profile_set_parse(&set, "t.yaml", BASE "profiles:\n  p: {from: b}\n"
                                      "  q: {from: p, dt: 0.005, space: sap}\n" MTRAN DEFAULTS,
                                      &err), 0, "%s", err.msg);
    cr_assert_eq(set.n, 3);
    cr_expect_str_eq(set.names, "p, q, m");
    cr_expect(set.prof[1].dt == 0.005 && set.prof[1].space == PH_SPACE_SAP);
    cr_expect(set.prof[1].iterations == 15 && set.prof[0].dt == 0.01);
    cr_expect(set.prof[2].mtran == 1 && set.def[MT_MTRAN] == 2);
}

Test(profiles, an_unset_field_is_named_with_the_profile_line)
{
    const char *msg = refused("profiles:\n  p: {dt: 0.01}\n" DEFAULTS);
    cr_expect(strstr(msg, "t.yaml:2") && strstr(msg, "profile p: robots is not set"), "%s", msg);
}

Test(profiles, bad_values_are_located)
{
    const char *msg = refused(BASE "profiles:\n  p: {from: b, dt: 2}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "t.yaml:26") && strstr(msg, "profile p: dt is 2, outside 1e-05 to "
                                                 "0.1"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b, solver: fast}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "solver: 'fast' is not one of quickstep, exact"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b, bang_bang: yes}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "bang_bang: 'yes' is not true or false"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b, mu_ground: {atron: 1}}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "mu_ground.atron-limited is missing"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b, max_contacts: 65}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "max_contacts is 65, outside 1 to 64"), "%s", msg);
}

Test(profiles, unknown_keys_names_and_defaults_are_refused)
{
    const char *msg = refused(BASE "profiles:\n  p: {from: b, damping: 1}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "unknown key 'damping' in profile p"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: c}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "from 'c', which is not defined above it"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b}\n  p: {from: b}\n" MTRAN DEFAULTS);
    cr_expect(strstr(msg, "t.yaml:27") && strstr(msg, "profile 'p' is defined twice"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b}\n" MTRAN
                  "defaults: {atron: p, atron-limited: p, mtran: p}\n");
    cr_expect(strstr(msg, "defaults: mtran is 'p', a profile made for other robots"), "%s", msg);
    msg = refused(BASE "profiles:\n  p: {from: b}\n" MTRAN "defaults: {atron: p, mtran: m}\n");
    cr_expect(strstr(msg, "defaults: atron-limited is missing"), "%s", msg);
}

/* `from` names a base: a list or a mapping there is refused at its line,
 * as not a name, before anything is looked up. */
Test(profiles, a_from_that_is_no_name_is_refused_at_its_line)
{
    const char *msg = refused(BASE "profiles:\n  p: {from: [b]}\n" MTRAN DEFAULTS);
    cr_expect_str_eq(msg, "t.yaml:26: profile p must be a single value, not a list (fix: write it as one "
                          "value, e.g. 1.5 or x1)");
}
