/* ph_broad: the broad phase of bounding spheres (profile `space: spheres`).
 * ODE's spaces recompute every hull's AABB from all its vertices each step
 * and then hash or sort the boxes: a fifth of a 90-module step. A sphere
 * around each geom moves with the geom's position alone, and sorting the
 * spheres along z (the millipedes' long axis) keeps the pair tests close to
 * linear in the geom count. The test is conservative: every pair whose
 * shapes can touch reaches the near-callback, as with ODE's spaces, so the
 * contacts are the same; only the order in which they reach the solver
 * differs (sim_host/README.md, "Speed"). */
#include "physics/ph_internal.h"

#include <math.h>

#include "module/mt_poly.h"

/* Covers the rounding of a geom's position and of the vertex radius. */
#define PH_BROAD_SLACK 1e-6

double ph_broad_radius(const mt_shape *s, const mt_poly *pl)
{
    switch (s->kind) {
    case MT_SHAPE_DOME_NORTH:
    case MT_SHAPE_DOME_SOUTH: {
        /* The hull's (or trimesh's) vertices are in the geom's frame. */
        double r2 = 0;
        for (int i = 0; i < pl->n_pts; i++) {
            const double *v = &pl->pts[3 * i];
            double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            r2 = d2 > r2 ? d2 : r2;
        }
        return sqrt(r2);
    }
    case MT_SHAPE_BOX:
        return sqrt(s->size[0] * s->size[0] + s->size[1] * s->size[1] +
                    s->size[2] * s->size[2]);
    case MT_SHAPE_CYLINDER:
        return sqrt(s->size[0] * s->size[0] + s->size[1] * s->size[1]);
    }
    return 0;
}

void ph_broad_init(ph_world *w)
{
    w->bp_rmax = 0;
    for (int i = 0; i < w->n_geom; i++) {
        w->bp_order[i] = i;
        w->bp_rmax = w->bp_r[i] > w->bp_rmax ? w->bp_r[i] : w->bp_rmax;
    }
}

/* Sort order: z, then the geom index, so the order (and with it the order
 * of the pairs) depends on the positions alone. */
static int ph_broad_before(const ph_world *w, int a, int b)
{
    double za = w->bp_c[a][2], zb = w->bp_c[b][2];
    return za < zb || (za == zb && a < b);
}

/* Insertion sort: the order changes little from one step to the next, so
 * this is about one pass. */
static void ph_broad_sort(ph_world *w)
{
    int *o = w->bp_order;
    for (int k = 1; k < w->n_geom; k++) {
        int t = o[k], j = k;
        for (; j > 0 && ph_broad_before(w, t, o[j - 1]); j--)
            o[j] = o[j - 1];
        o[j] = t;
    }
}

static int ph_broad_overlap(const ph_world *w, int a, int b)
{
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double d = w->bp_c[a][k] - w->bp_c[b][k];
        d2 += d * d;
    }
    double s = w->bp_r[a] + w->bp_r[b] + PH_BROAD_SLACK;
    return d2 <= s * s;
}

void ph_broad_collide(ph_world *w, void *data, dNearCallback *cb)
{
    for (int i = 0; i < w->n_geom; i++) {
        const dReal *p = dGeomGetPosition(w->geom[i]);
        for (int k = 0; k < 3; k++)
            w->bp_c[i][k] = p[k];
    }
    ph_broad_sort(w);
    for (int k = 0; k < w->n_geom; k++) {
        int a = w->bp_order[k];
        /* The ground is the plane y = 0. */
        if (w->bp_c[a][1] - w->bp_r[a] <= PH_BROAD_SLACK)
            cb(data, w->geom[a], w->ground);
        double reach = w->bp_c[a][2] + w->bp_r[a] + w->bp_rmax + PH_BROAD_SLACK;
        dBodyID ba = dGeomGetBody(w->geom[a]);
        for (int m = k + 1; m < w->n_geom; m++) {
            int b = w->bp_order[m];
            if (w->bp_c[b][2] > reach)
                break;
            if (dGeomGetBody(w->geom[b]) != ba && ph_broad_overlap(w, a, b))
                cb(data, w->geom[a], w->geom[b]);
        }
    }
}
