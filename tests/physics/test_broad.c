/* The sphere broad phase (physics/ph_broad.c) against ODE's hash space: in
 * the same world state, step after step of random movement, both hand the
 * narrow phase the pairs that touch, so the contacts are the same, bit for
 * bit. White-box (both broad phases run on one world), so it includes the
 * world's internals. */
#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>

#include "gait/gt_gait.h"
#include "physics/ph_internal.h"
#include "tp_util.h"

/* One touching pair: geoms in index order (the ground last), its contacts. */
typedef struct {
    int lo, hi, n;
    dContactGeom c[PH_CONTACT_CAP];
} pair_rec;

typedef struct {
    ph_world *w;
    int n;
    pair_rec rec[512];
} recorder;

static int geom_index(const ph_world *w, dGeomID g)
{
    return g == w->ground ? w->n_geom : (int)((int *)dGeomGetData(g) - w->geom_mod);
}

/* Records what the narrow phase finds for a pair, whichever order the broad
 * phase named its geoms in. */
static void record(void *data, dGeomID a, dGeomID b)
{
    recorder *r = data;
    if (dGeomGetBody(a) == dGeomGetBody(b))
        return;
    int ia = geom_index(r->w, a), ib = geom_index(r->w, b);
    pair_rec *p = &r->rec[r->n];
    memset(p, 0, sizeof *p);
    p->lo = ia < ib ? ia : ib;
    p->hi = ia < ib ? ib : ia;
    dGeomID lo = ia < ib ? a : b, hi = ia < ib ? b : a;
    p->n = dCollide(lo, hi, PH_CONTACT_CAP, p->c, sizeof p->c[0]);
    if (p->n > 0) {
        cr_assert_lt(r->n, 511, "more touching pairs than the recorder holds");
        r->n++;
    }
}

static int by_pair(const void *x, const void *y)
{
    const pair_rec *a = x, *b = y;
    return a->lo != b->lo ? a->lo - b->lo : a->hi - b->hi;
}

/* Steps a robot under random actions in a world with ODE's hash space (the
 * profile); before every step both broad phases must give identical
 * contacts. Returns the module pairs (not the ground)
 * seen touching, summed over the steps. */
static int compare(const char *profile, const char *robot, const char *gait, int steps,
                   uint64_t seed)
{
    rb_model *m = tp_load(robot);
    sh_err err;
    gt_gait *g = gt_gait_load(gait, m, &err);
    cr_assert_not_null(g, "%s", err.msg);
    const ph_profile *prof = ph_profile_find(profile);
    cr_assert(prof && prof->space == PH_SPACE_HASH, "%s should use ODE's hash space", profile);
    ph_world *w = tp_world(m, prof);
    gt_run run;
    gt_run_init(&run, g, seed);
    static recorder a, b;
    a.w = b.w = w;
    int module_pairs = 0, ground_pairs = 0;
    for (int i = 0; i < steps; i++) {
        a.n = b.n = 0;
        dSpaceCollide(w->space, &a, record);
        ph_broad_collide(w, &b, record);
        qsort(a.rec, (size_t)a.n, sizeof a.rec[0], by_pair);
        qsort(b.rec, (size_t)b.n, sizeof b.rec[0], by_pair);
        cr_assert_eq(a.n, b.n, "%s step %d: hash space %d touching pairs, spheres %d", robot, i,
                     a.n, b.n);
        for (int k = 0; k < a.n; k++) {
            cr_assert(memcmp(&a.rec[k], &b.rec[k], sizeof a.rec[k]) == 0,
                      "%s step %d: pair %d-%d differs", robot, i, a.rec[k].lo, a.rec[k].hi);
            if (a.rec[k].hi == w->n_geom)
                ground_pairs++;
            else
                module_pairs++;
        }
        gt_apply(g, &run, w, i * w->prof.dt);
        cr_assert_eq(ph_world_step(w, 1), 0, "%s", ph_world_error(w));
    }
    cr_log_info("%s, %d steps: %d ground and %d module pairs touching, the same in both",
                robot, steps, ground_pairs, module_pairs);
    cr_expect_gt(ground_pairs, steps, "%s never on the ground", robot);
    ph_world_destroy(w);
    gt_gait_free(g);
    rb_model_free(m);
    return module_pairs;
}

#define A "ussr-asran-hash"
#define M "ussr-mtran-asran"

Test(broad, spheres_find_the_contacts_of_odes_space_atron)
{
    const char *g = "robots/gaits/random-actions.yaml";
    int touching = compare(A, "robots/atron-millipede-L08.yaml", g, 3000, 1);
    touching += compare(A, "robots/atron-snake7.yaml", g, 3000, 2);
    touching += compare(A, "robots/atron-quadruped.yaml", g, 3000, 3);
    cr_expect_gt(touching, 0, "no module pair ever touched: the test covers the ground only");
}

Test(broad, spheres_find_the_contacts_of_odes_space_mtran)
{
    const char *g = "robots/gaits/random-setpoints.yaml";
    int touching = compare(M, "robots/mtran-walker.yaml", g, 4000, 4);
    touching += compare(M, "robots/mtran-caterpillar.yaml", g, 4000, 5);
    cr_expect_gt(touching, 0, "no module pair ever touched: the test covers the ground only");
}

Test(broad, trimesh_hemispheres_need_a_space)
{
    ph_profile_set *set = calloc(1, sizeof *set);
    cr_assert_not_null(set);
    const char *text = "bases:\n"
                       "  b: {robots: atron, dt: 0.01, gravity: 9.82, erp: 0.8, cfm: 1e-4,\n"
                       "      joint_cfm: 1e-4, solver: quickstep, iterations: 15,\n"
                       "      hemispheres: trimesh, latches: merged, surface_layer: 0.001,\n"
                       "      linear_damping: 0.5, mu_ground: {atron: 1, atron-limited: 1,\n"
                       "      mtran: 1}, mu_module: 0.5, max_contacts: 8,\n"
                       "      contact_spread: false, space: hash, explode_speed: 20,\n"
                       "      guard_torque: {atron: 0, atron-limited: 0, mtran: 0},\n"
                       "      bang_bang: false, box_inertia: false, mtran_masses: false}\n"
                       "profiles:\n"
                       "  ok: {from: b}\n"
                       "  bad: {from: b, space: spheres}\n"
                       "defaults: {atron: ok, atron-limited: ok, mtran: ok}\n";
    sh_err err;
    cr_expect_neq(ph_profile_set_parse(set, "p.yaml", text, &err), 0);
    cr_expect(strstr(err.msg, "p.yaml:12:") && strstr(err.msg, "profile bad") &&
                  strstr(err.msg, "spheres") && strstr(err.msg, "fix:"),
              "%s", err.msg);
    free(set);
}
