/* ap_dump: JSON writer for world geometry, through jansson (names and paths
 * from the robot file are escaped). */
#include "app/ap_dump.h"

#include <jansson.h>
#include <math.h>
#include <stdbool.h>

#include "common/sh_math.h"

/* Face corners to 10 um: the pictures need no more, and the file stays small. */
static json_t *coarse(double x)
{
    return json_real(round(x * 1e5) / 1e5);
}

static json_t *vec(const double *v, int n, bool round_it)
{
    json_t *a = json_array();
    for (int i = 0; a && i < n; i++)
        json_array_append_new(a, round_it ? coarse(v[i]) : json_real(v[i]));
    return a;
}

static json_t *ap_dump_face(const mt_poly *pl, const unsigned *face, const double pos[3],
                            const double R[9])
{
    json_t *f = json_array();
    for (unsigned k = 0; f && k < face[0]; k++) {
        double q[3];
        sh_m3_mulv(q, R, &pl->pts[3 * face[1 + k]]);
        sh_v3_add(q, q, pos);
        json_array_append_new(f, vec(q, 3, true));
    }
    return f;
}

static void ap_dump_part(json_t *shapes, const ph_world *w, int m, int p)
{
    const rb_model *md = ph_world_model(w);
    const mt_part *pt = &mt_get(md->mod[m].type)->part[p];
    double pos[3], R[9];
    ph_world_part_pose(w, m, p, pos, R);
    for (int s = 0; s < pt->n_shape; s++) {
        const mt_poly *pl = &md->poly[md->mod[m].type][p][s];
        json_t *faces = json_array();
        for (int k = 0, at = 0; faces && k < pl->n_faces; k++) {
            json_array_append_new(faces, ap_dump_face(pl, &pl->polys[at], pos, R));
            at += 1 + (int)pl->polys[at];
        }
        /* The part pose lets readers recover the shape in the part's frame
         * (the viewer moves it with the logged POSES). */
        json_array_append_new(shapes, json_pack("{s:s, s:i, s:o, s:o, s:o}", "module",
                                                md->mod[m].name, "part", p, "pos", vec(pos, 3, false),
                                                "R", vec(R, 9, false), "faces", faces));
    }
}

static json_t *ap_dump_connectors(const ph_world *w)
{
    const rb_model *md = ph_world_model(w);
    json_t *out = json_array();
    for (int m = 0; out && m < md->n_mod; m++) {
        const mt_type *t = mt_get(md->mod[m].type);
        for (int c = 0; c < t->n_conn; c++) {
            double p[3], n[3];
            ph_world_conn_world(w, m, c, p, n);
            json_array_append_new(out, json_pack("{s:s, s:i, s:i, s:i, s:o}", "module",
                                                 md->mod[m].name, "index", c, "male",
                                                 t->conn[c].male, "attached",
                                                 ph_world_attached(w, m, c, NULL, NULL), "pos",
                                                 vec(p, 3, true)));
        }
    }
    return out;
}

int ap_dump_geometry(FILE *f, const ph_world *w)
{
    const rb_model *md = ph_world_model(w);
    json_t *shapes = json_array();
    for (int m = 0; shapes && m < md->n_mod; m++)
        for (int p = 0; p < mt_get(md->mod[m].type)->n_part; p++)
            ap_dump_part(shapes, w, m, p);
    /* NULL (and nothing printed) if a string is not UTF-8 or memory ran out. */
    json_t *root = json_pack("{s:s, s:s, s:s, s:o, s:o}", "robot", md->name, "file", md->file,
                             "up", "y", "shapes", shapes, "connectors", ap_dump_connectors(w));
    int rc = root && json_dumpf(root, f, JSON_COMPACT | JSON_REAL_PRECISION(9)) == 0 &&
                     fputc('\n', f) != EOF ? 0 : -1;
    json_decref(root);
    return rc;
}
