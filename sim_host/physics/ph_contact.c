/* ph_contact: the collision near-callback. Parts of one module and modules
 * latched to each other do not collide (their shapes meet at the
 * connectors; USSR likewise discarded deep mesh-mesh contacts). */
#include "ph_internal.h"

#include <string.h>

static double ph_contact_mu(const ph_world *w, dGeomID a, dGeomID b)
{
    if (dGeomGetBody(a) && dGeomGetBody(b))
        return w->prof.mu_module;
    dGeomID g = dGeomGetBody(a) ? a : b;
    int mod = *(const int *)dGeomGetData(g);
    return w->prof.mu_ground[w->model->mod[mod].type];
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
    int cap = w->prof.max_contacts < PH_CONTACT_CAP ? w->prof.max_contacts
                                                     : PH_CONTACT_CAP;
    int n = dCollide(a, b, cap, w->cbuf, sizeof w->cbuf[0]);
    if (n == 0)
        return;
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
