/* ph_world_state_*: a saved state restores into the same or a fresh world
 * of the same model and profile, and both go on step for step as the saved
 * world did; bytes that do not fit are refused and change nothing. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/ph_internal.h"
#include "tp_util.h"

/* Every joint turning at its own speed: the bodies roll, slide and touch. */
static void drive(ph_world *w, const rb_model *m)
{
    for (int i = 0; i < m->n_mod; i++)
        ph_world_set_command(w, i, 0, PH_MODE_VELOCITY, 0.3 * (i + 1) * (i % 2 ? -1 : 1));
}

/* COM and every joint angle after each of n steps. */
static void trace(ph_world *w, const rb_model *m, int n, double *out)
{
    for (int s = 0; s < n; s++) {
        cr_assert_eq(ph_world_step(w, 1), 0);
        ph_world_com(w, out);
        out += 3;
        for (int i = 0; i < m->n_mod; i++)
            *out++ = ph_world_joint_angle(w, i, 0);
    }
}

static void check_profile(const char *robot, const char *profile)
{
    rb_model *m = tp_load(robot);
    const ph_profile *p = profile ? ph_profile_find(profile) : ph_profile_default(m->mod[0].type);
    cr_assert_not_null(p);
    ph_world *a = tp_world(m, p), *b = tp_world(m, p);
    drive(a, m);
    cr_assert_eq(ph_world_step(a, 300), 0);
    size_t n = ph_world_state_size(a);
    unsigned char *st = malloc(n);
    ph_world_state_save(a, st);
    int steps = 400, per = 3 + m->n_mod;
    double *ref = malloc(sizeof(double) * steps * per), *got = malloc(sizeof(double) * steps * per);
    trace(a, m, steps, ref);
    sh_err err = {0};
    cr_assert_eq(ph_world_state_restore(a, st, n, &err), 0, "%s", err.msg);
    trace(a, m, steps, got);
    cr_expect_eq(memcmp(ref, got, sizeof(double) * steps * per), 0, "%s: same world differs", profile);
    cr_assert_eq(ph_world_state_restore(b, st, n, &err), 0, "%s", err.msg);
    memset(got, 0, sizeof(double) * steps * per);
    trace(b, m, steps, got);
    cr_expect_eq(memcmp(ref, got, sizeof(double) * steps * per), 0, "%s: fresh world differs", profile);
    cr_expect_eq(ph_world_time(b), ph_world_time(a));
    /* the contact counts are part of the state (ph_world_contact_count) */
    long pa, ca, pb, cb;
    ph_world_contact_count(a, &pa, &ca);
    ph_world_contact_count(b, &pb, &cb);
    cr_expect(pa == pb && ca == cb && ca > 0, "contacts: %ld pairs %ld joints, fresh %ld %ld", pa, ca, pb, cb);
    free(ref);
    free(got);
    free(st);
    ph_world_destroy(a);
    ph_world_destroy(b);
    rb_model_free(m);
}

Test(state, restores_exactly_default_profile)
{
    check_profile("robots/atron-crawler.yaml", NULL);
}

Test(state, restores_exactly_hash_space_and_fixed_latches)
{
    check_profile("robots/atron-crawler.yaml", "ussr-asran-fixed");
}

Test(state, refuses_bytes_that_do_not_fit)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml"), *s = tp_load("robots/atron-snake7.yaml");
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    ph_world *a = tp_world(m, p), *other = tp_world(s, p);
    size_t n = ph_world_state_size(a);
    unsigned char *st = malloc(n), *keep = malloc(n), *now = malloc(n);
    ph_world_state_save(a, st);
    memcpy(keep, st, n);
    sh_err err = {0};
    cr_expect_eq(ph_world_state_restore(other, st, n, &err), -1);
    cr_expect(strstr(err.msg, "another robot"), "%s", err.msg);
    /* "file: what (fix: ...)", the robot file without a line (sh_err.h) */
    char want[600];
    snprintf(want, sizeof want, "%s: physics state refused: ", s->file);
    cr_expect(strncmp(err.msg, want, strlen(want)) == 0, "no '%s' at the start of: %s", want, err.msg);
    cr_expect(strstr(err.msg, " (fix: restore a state saved from a world of this robot and profile)"),
              "%s", err.msg);
    cr_expect_eq(ph_world_state_restore(a, st, n - 1, &err), -1);
    st[n - 1] ^= 0x7f; /* the broad phase's order */
    cr_expect_eq(ph_world_state_restore(a, st, n, &err), -1);
    cr_expect(strstr(err.msg, "permutation"), "%s", err.msg);
    ph_world_state_save(a, now);
    cr_expect_eq(memcmp(now, keep, n), 0, "a refused state changed the world");
    free(st);
    free(keep);
    free(now);
    ph_world_destroy(a);
    ph_world_destroy(other);
    rb_model_free(m);
    rb_model_free(s);
}

/* A world broken by an ODE error saves a state that nothing restores, and
 * a broken world takes no state (its only safe use is destroy). */
Test(state, broken_worlds_give_and_take_no_state)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml");
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    ph_world *bad = tp_world(m, p), *good = tp_world(m, p);
    size_t n = ph_world_state_size(good);
    unsigned char *st = malloc(n);
    ph_world_state_save(good, st);
    dBodySetAngularVel(bad->body[0], NAN, 0, 0);
    cr_assert_eq(ph_world_step(bad, 5), -1);
    sh_err err = {0};
    cr_expect_eq(ph_world_state_restore(bad, st, n, &err), -1);
    cr_expect(strstr(err.msg, "broken"), "%s", err.msg);
    ph_world_state_save(bad, st);
    cr_expect_eq(ph_world_state_restore(good, st, n, &err), -1);
    cr_expect(strstr(err.msg, "broken by an ODE error"), "%s", err.msg);
    free(st);
    ph_world_destroy(bad);
    ph_world_destroy(good);
    rb_model_free(m);
}

/* Steps until the world has fewer than n connections (at most `limit`). */
static int steps_to_open(ph_world *w, int n, int limit)
{
    int s = 0;
    while (ph_world_n_connections(w) >= n && s < limit) {
        cr_assert_eq(ph_world_step(w, 1), 0);
        s++;
    }
    return s;
}

/* A state saved while a latch is releasing holds when the release ends
 * (MT_DISCONNECT_TIME after it began): restored into a world releasing
 * the same latch since another time, it opens when the saved one does. */
Test(state, a_release_in_progress_ends_when_the_saved_one_would)
{
    rb_model *m = tp_load("robots/atron-crawler.yaml");
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    ph_world *a = tp_world(m, p), *b = tp_world(m, p);
    int mod = m->link[0].mod[0], con = m->link[0].con[0], n = ph_world_n_connections(a);
    sh_err err = {0};
    cr_assert_eq(ph_world_disconnect(a, mod, con, &err), 0, "%s", err.msg);
    tp_run(a, 1.0);
    tp_run(b, 0.3);
    cr_assert_eq(ph_world_disconnect(b, mod, con, &err), 0, "%s", err.msg);
    tp_run(b, 0.2);
    size_t size = ph_world_state_size(a);
    unsigned char *st = malloc(size);
    ph_world_state_save(a, st);
    cr_assert_eq(ph_world_state_restore(b, st, size, &err), 0, "%s", err.msg);
    int limit = (int)lround(2 * MT_DISCONNECT_TIME / p->dt);
    int in_a = steps_to_open(a, n, limit), in_b = steps_to_open(b, n, limit);
    cr_assert_lt(in_a, limit, "the latch never opened");
    cr_expect_eq(in_b, in_a, "restored: the latch opens after %d steps, saved: after %d", in_b, in_a);
    cr_expect_float_eq(ph_world_time(b), ph_world_time(a), 1e-9);
    free(st);
    ph_world_destroy(a);
    ph_world_destroy(b);
    rb_model_free(m);
}
