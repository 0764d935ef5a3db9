/* mt_poly: construction of dome, box and cylinder polytopes. */
#include "module/mt_poly.h"

#include "common/sh_math.h"

static int mg_add_pt(mt_poly *p, const mt_shape *s, double x, double y, double z)
{
    double *o = &p->pts[3 * p->n_pts];
    o[0] = s->pos[0] + x; o[1] = s->pos[1] + y; o[2] = s->pos[2] + z;
    return p->n_pts++;
}

/* Appends a face from vertex indices ordered counter-clockwise seen from
 * outside and derives its plane from the first three vertices. */
static void mg_add_face(mt_poly *p, const int *idx, int n)
{
    const double *a = &p->pts[3 * idx[0]], *b = &p->pts[3 * idx[1]],
                 *c = &p->pts[3 * idx[2]];
    double e1[3], e2[3], nrm[3];
    sh_v3_sub(e1, b, a);
    sh_v3_sub(e2, c, a);
    sh_v3_cross(nrm, e1, e2);
    double len = sh_v3_norm(nrm);
    double *pl = &p->planes[4 * p->n_faces];
    for (int k = 0; k < 3; k++)
        pl[k] = nrm[k] / len;
    pl[3] = sh_v3_dot(pl, a);
    p->polys[p->n_poly_words++] = (unsigned)n;
    for (int k = 0; k < n; k++)
        p->polys[p->n_poly_words++] = (unsigned)idx[k];
    for (int k = 1; k + 1 < n; k++) {
        p->tris[p->n_tri_idx++] = (unsigned)idx[0];
        p->tris[p->n_tri_idx++] = (unsigned)idx[k];
        p->tris[p->n_tri_idx++] = (unsigned)idx[k + 1];
    }
    p->n_faces++;
}

/* Flattened dome like USSR's mediumATRON mesh: equator radius size[0], pole
 * height size[1], rings on an ellipse and a small flat cap at the pole (a
 * pointed pole made a module standing on it wobble and the robot creep);
 * dir = +1 (south, +z) or -1 (north, -z). */
static void mg_build_dome(const mt_shape *s, int dir, mt_poly *p)
{
    const int na = MG_DOME_AZIMUTH, nr = MG_DOME_RINGS;
    for (int r = 0; r <= nr; r++) {
        double el = (SH_PI / 2.0) * r / nr;
        double rad = r < nr ? s->size[0] * cos(el) : MG_DOME_CAP;
        double z = r < nr ? s->size[1] * sin(el) : s->size[1];
        for (int a = 0; a < na; a++) {
            /* Half-step azimuth offset: lattice orientations (multiples of
             * 45 deg) then rest on a flat edge, not on a vertex that would
             * roll the module over by half an edge. */
            double az = 2.0 * SH_PI * (a + 0.5) / na;
            mg_add_pt(p, s, rad * cos(az), dir * rad * sin(az), dir * z);
        }
    }
    /* Building the north dome with y mirrored keeps every winding below
     * counter-clockwise from outside for both domes. */
    int base[MG_DOME_AZIMUTH], top[MG_DOME_AZIMUTH];
    for (int a = 0; a < na; a++) {
        base[a] = na - 1 - a;
        top[a] = nr * na + a;
    }
    mg_add_face(p, base, na);
    for (int r = 0; r < nr; r++)
        for (int a = 0; a < na; a++) {
            int b = (a + 1) % na;
            int q[4] = {r * na + a, r * na + b, (r + 1) * na + b, (r + 1) * na + a};
            mg_add_face(p, q, 4);
        }
    mg_add_face(p, top, na);
}

static void mg_build_box(const mt_shape *s, mt_poly *p)
{
    for (int i = 0; i < 8; i++)
        mg_add_pt(p, s, (i & 1 ? 1 : -1) * s->size[0],
                  (i & 2 ? 1 : -1) * s->size[1], (i & 4 ? 1 : -1) * s->size[2]);
    static const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (int f = 0; f < 6; f++)
        mg_add_face(p, faces[f], 4);
}

/* Cylinder along local y as an inscribed prism (for checks and pictures
 * only: the physics uses ODE's exact cylinder). */
static void mg_build_cylinder(const mt_shape *s, mt_poly *p)
{
    const int n = MG_CYL_SIDES;
    for (int end = 0; end < 2; end++)
        for (int a = 0; a < n; a++) {
            double az = 2.0 * SH_PI * a / n;
            mg_add_pt(p, s, s->size[0] * cos(az), end ? s->size[1] : -s->size[1],
                      -s->size[0] * sin(az));
        }
    int top[MG_CYL_SIDES], bottom[MG_CYL_SIDES];
    for (int a = 0; a < n; a++) {
        top[a] = n + a;
        bottom[a] = n - 1 - a;
    }
    mg_add_face(p, top, n);
    mg_add_face(p, bottom, n);
    for (int a = 0; a < n; a++) {
        int b = (a + 1) % n;
        int q[4] = {a, b, n + b, n + a};
        mg_add_face(p, q, 4);
    }
}

void mt_poly_build(const mt_shape *shape, mt_poly *out)
{
    out->n_pts = out->n_faces = out->n_poly_words = out->n_tri_idx = 0;
    switch (shape->kind) {
    case MT_SHAPE_DOME_NORTH: mg_build_dome(shape, -1, out); break;
    case MT_SHAPE_DOME_SOUTH: mg_build_dome(shape, +1, out); break;
    case MT_SHAPE_BOX: mg_build_box(shape, out); break;
    case MT_SHAPE_CYLINDER: mg_build_cylinder(shape, out); break;
    }
}
