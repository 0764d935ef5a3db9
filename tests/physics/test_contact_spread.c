/* The contact spreading (physics/ph_contact.c, profile key contact_spread):
 * of a pair's contacts the deepest is kept first, then each time one of
 * those farthest from the contacts kept so far.  Checked on an ATRON
 * module standing on a pole cap (16 contacts with the ground) against all
 * of them, found here by dCollide in the same state: the property, not
 * the tie order.  White-box (the world's geoms and contact buffer). */
#include <criterion/criterion.h>

#include "physics/ph_internal.h"
#include "tp_util.h"

static double dist2(const dContactGeom *a, const dContactGeom *b)
{
    double d = 0;
    for (int k = 0; k < 3; k++)
        d += (a->pos[k] - b->pos[k]) * (a->pos[k] - b->pos[k]);
    return d;
}

/* The distance from c to the nearest of the first k kept contacts. */
static double from_kept(const dContactGeom *c, const dContactGeom *kept, int k)
{
    double best = dist2(c, &kept[0]);
    for (int j = 1; j < k; j++) {
        double d = dist2(c, &kept[j]);
        best = d < best ? d : best;
    }
    return best;
}

static int is_kept(const dContactGeom *c, const dContactGeom *kept, int k)
{
    for (int j = 0; j < k; j++)
        if (dist2(c, &kept[j]) == 0)
            return 1;
    return 0;
}

/* The contacts ph_contact_near kept for geom g on the ground, against all of them. */
static int check_pair(ph_world *w, int g)
{
    dContactGeom all[PH_CONTACT_CAP];
    int n = dCollide(w->geom[g], w->ground, PH_CONTACT_CAP, all, sizeof all[0]);
    int keep = w->prof.max_contacts;
    if (n <= keep)
        return 0;
    ph_contact_near(w, w->geom[g], w->ground);
    const dContactGeom *kept = w->cbuf;
    for (int i = 0; i < n; i++)
        cr_expect(all[i].depth <= kept[0].depth, "geom %d: contact %d is deeper than the first kept", g, i);
    for (int k = 1; k < keep; k++) {
        double farthest = 0;
        for (int i = 0; i < n; i++)
            if (!is_kept(&all[i], kept, k)) {
                double d = from_kept(&all[i], kept, k);
                farthest = d > farthest ? d : farthest;
            }
        cr_expect(from_kept(&kept[k], kept, k) == farthest,
                  "geom %d: kept contact %d is %.3g mm from those before it, the farthest %.3g mm", g, k,
                  sqrt(from_kept(&kept[k], kept, k)) * 1e3, sqrt(farthest) * 1e3);
    }
    return 1;
}

Test(contact_spread, keeps_the_deepest_then_each_time_the_farthest)
{
    sh_err err;
    rb_model *m = tp_load_text("name: one\nmodules:\n  - {name: a, type: atron, pos: [0, 0, 0], rot: [[x, 90]]}\n", &err, NULL, 0);
    cr_assert_not_null(m, "%s", err.msg);
    ph_world *w = tp_world(m, ph_profile_find("ussr-contacts4"));
    cr_assert(w->prof.contact_spread && w->prof.max_contacts == 4, "setup: ussr-contacts4 spreads 4 contacts");
    tp_run(w, 0.5);
    int checked = 0;
    for (int g = 0; g < w->n_geom; g++)
        checked += check_pair(w, g);
    cr_assert(checked > 0, "setup: no geom touches the ground with more than 4 contacts");
    ph_world_destroy(w);
    rb_model_free(m);
}
