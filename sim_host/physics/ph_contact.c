/* ph_contact: the collision near-callback. Parts of one module and modules
 * latched to each other do not collide (their shapes meet at the
 * connectors; USSR likewise discarded deep mesh-mesh contacts). */
#include "physics/ph_internal.h"

#include <string.h>

static double ph_contact_mu(const ph_world *w, dGeomID a, dGeomID b)
{
    if (dGeomGetBody(a) && dGeomGetBody(b))
        return w->prof.mu_module;
    dGeomID g = dGeomGetBody(a) ? a : b;
    int mod = *(const int *)dGeomGetData(g);
    return w->prof.mu_ground[w->model->mod[mod].type];
}

static double ph_dist2(const dContactGeom *a, const dContactGeom *b)
{
    double d = 0;
    for (int k = 0; k < 3; k++)
        d += (a->pos[k] - b->pos[k]) * (a->pos[k] - b->pos[k]);
    return d;
}

/* Keeps `keep` of the n contacts in c, spread over the contact patch:
 * the deepest first, then each time the one farthest from those kept
 * (ties: the lower index). ODE's convex-plane collider lists vertices in
 * the hull's order, so its first 8 of an ATRON pole cap's 16 are one half
 * of the cap; spread ones span the whole cap with fewer solver rows. */
static int ph_contact_spread(dContactGeom *c, int n, int keep)
{
    if (n <= keep)
        return n;
    int best = 0;
    for (int i = 1; i < n; i++)
        if (c[i].depth > c[best].depth)
            best = i;
    dContactGeom t = c[0];
    c[0] = c[best];
    c[best] = t;
    double near[PH_CONTACT_CAP];
    for (int i = 1; i < n; i++)
        near[i] = ph_dist2(&c[i], &c[0]);
    for (int k = 1; k < keep; k++) {
        int far = k;
        for (int i = k + 1; i < n; i++)
            if (near[i] > near[far])
                far = i;
        t = c[k];
        c[k] = c[far];
        c[far] = t;
        double tn = near[k];
        near[k] = near[far];
        near[far] = tn;
        for (int i = k + 1; i < n; i++) {
            double d = ph_dist2(&c[i], &c[k]);
            near[i] = d < near[i] ? d : near[i];
        }
    }
    return keep;
}

void ph_contact_near(void *data, dGeomID a, dGeomID b)
{
    ph_world *w = data;
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (ba == bb)
        return;
    if (ba && bb) {
        int ma = *(const int *)dGeomGetData(a), mb = *(const int *)dGeomGetData(b);
        if (ma == mb || ph_conn_adjacent(w, ma, mb))
            return;
    }
    int keep = w->prof.max_contacts < PH_CONTACT_CAP ? w->prof.max_contacts
                                                      : PH_CONTACT_CAP;
    int n = dCollide(a, b, w->prof.contact_spread ? PH_CONTACT_CAP : keep,
                     w->cbuf, sizeof w->cbuf[0]);
    if (n == 0)
        return;
    if (w->prof.contact_spread)
        n = ph_contact_spread(w->cbuf, n, keep);
    w->n_pairs++;
    w->n_contacts += n;
    double mu = ph_contact_mu(w, a, b);
    for (int i = 0; i < n; i++) {
        dContact c;
        memset(&c, 0, sizeof c);
        c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
        c.surface.mu = mu;
        c.surface.soft_erp = w->prof.erp;
        c.surface.soft_cfm = w->prof.cfm;
        c.geom = w->cbuf[i];
        dJointID j = dJointCreateContact(w->world, w->contacts, &c);
        dJointAttach(j, ba, bb);
    }
}
