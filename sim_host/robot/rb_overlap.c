/* rb_overlap: interpenetration depth between two modules' shapes with
 * libccd's MPR on the shape polytopes (the same hulls ODE collides). */
#include "robot/rb_internal.h"

#include <ccd/ccd.h>

#include "common/sh_math.h"

typedef struct {
    const mt_poly *poly;
    double R[9], t[3];
} rb_obj;

static void rb_obj_point(const rb_obj *o, int i, double out[3])
{
    sh_m3_mulv(out, o->R, &o->poly->pts[3 * i]);
    sh_v3_add(out, out, o->t);
}

static void rb_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *vec)
{
    const rb_obj *o = obj;
    double d[3] = {dir->v[0], dir->v[1], dir->v[2]}, p[3];
    rb_obj_point(o, 0, p);
    double best = sh_v3_dot(p, d);
    for (int i = 1; i < o->poly->n_pts; i++) {
        double q[3];
        rb_obj_point(o, i, q);
        double s = sh_v3_dot(q, d);
        if (s > best) {
            best = s;
            p[0] = q[0]; p[1] = q[1]; p[2] = q[2];
        }
    }
    ccdVec3Set(vec, p[0], p[1], p[2]);
}

static void rb_center(const void *obj, ccd_vec3_t *center)
{
    const rb_obj *o = obj;
    double c[3] = {0, 0, 0}, q[3];
    for (int i = 0; i < o->poly->n_pts; i++) {
        rb_obj_point(o, i, q);
        sh_v3_add(c, c, q);
    }
    ccdVec3Set(center, c[0] / o->poly->n_pts, c[1] / o->poly->n_pts,
               c[2] / o->poly->n_pts);
}

static double rb_pair_depth(const rb_obj *a, const rb_obj *b)
{
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = rb_support;
    ccd.support2 = rb_support;
    ccd.center1 = rb_center;
    ccd.center2 = rb_center;
    ccd.mpr_tolerance = 1e-7;
    ccd_real_t depth;
    ccd_vec3_t dir, pos;
    if (ccdMPRPenetration(a, b, &ccd, &depth, &dir, &pos) != 0)
        return 0.0;
    return depth;
}

static int rb_objs(const rb_model *m, int mod, rb_obj *out)
{
    const mt_type *t = mt_get(m->mod[mod].type);
    int n = 0;
    for (int p = 0; p < t->n_part; p++) {
        double pos[3], R[9];
        rb_model_part_pose(m, mod, p, pos, R);
        for (int s = 0; s < t->part[p].n_shape; s++, n++) {
            out[n].poly = &m->poly[m->mod[mod].type][p][s];
            for (int k = 0; k < 9; k++)
                out[n].R[k] = R[k];
            for (int k = 0; k < 3; k++)
                out[n].t[k] = pos[k];
        }
    }
    return n;
}

double rb_overlap_depth(const rb_model *m, int a, int b)
{
    rb_obj oa[MT_MAX_PARTS * MT_MAX_SHAPES], ob[MT_MAX_PARTS * MT_MAX_SHAPES];
    int na = rb_objs(m, a, oa), nb = rb_objs(m, b, ob);
    double worst = 0.0;
    for (int i = 0; i < na; i++)
        for (int j = 0; j < nb; j++) {
            double d = rb_pair_depth(&oa[i], &ob[j]);
            if (d > worst)
                worst = d;
        }
    return worst;
}
