/* sh_dump: JSON writer for world geometry. */
#include "sh_dump.h"

#include "sh_math.h"

static void sh_dump_face(FILE *f, const mg_poly *pl, const unsigned *face,
                         const double pos[3], const double R[9])
{
    fputc('[', f);
    for (unsigned k = 0; k < face[0]; k++) {
        double q[3];
        sh_m3_mulv(q, R, &pl->pts[3 * face[1 + k]]);
        sh_v3_add(q, q, pos);
        fprintf(f, "%s[%.5f,%.5f,%.5f]", k ? "," : "", q[0], q[1], q[2]);
    }
    fputc(']', f);
}

static void sh_dump_part(FILE *f, const ph_world *w, int m, int p)
{
    const rb_model *md = ph_world_model(w);
    const mt_part *pt = &mt_get(md->mod[m].type)->part[p];
    double pos[3], R[9];
    ph_world_part_pose(w, m, p, pos, R);
    for (int s = 0; s < pt->n_shape; s++) {
        const mg_poly *pl = &md->poly[md->mod[m].type][p][s];
        /* The part pose lets readers recover the shape in the part's frame
         * (the viewer moves it with the logged POSES). */
        fprintf(f, "%s{\"module\":\"%s\",\"part\":%d,\"pos\":[%.9g,%.9g,%.9g],"
                "\"R\":[%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g],\"faces\":[",
                (m || p || s) ? ",\n" : "", md->mod[m].name, p, pos[0], pos[1], pos[2],
                R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]);
        int at = 0;
        for (int k = 0; k < pl->n_faces; k++) {
            if (k)
                fputc(',', f);
            sh_dump_face(f, pl, &pl->polys[at], pos, R);
            at += 1 + (int)pl->polys[at];
        }
        fputs("]}", f);
    }
}

static void sh_dump_connectors(FILE *f, const ph_world *w)
{
    const rb_model *md = ph_world_model(w);
    int first = 1;
    for (int m = 0; m < md->n_mod; m++) {
        const mt_type *t = mt_get(md->mod[m].type);
        for (int c = 0; c < t->n_conn; c++) {
            double p[3], n[3];
            ph_world_conn_world(w, m, c, p, n);
            fprintf(f, "%s{\"module\":\"%s\",\"index\":%d,\"male\":%d,"
                    "\"attached\":%d,\"pos\":[%.5f,%.5f,%.5f]}",
                    first ? "" : ",\n", md->mod[m].name, c, t->conn[c].male,
                    ph_world_attached(w, m, c, NULL, NULL), p[0], p[1], p[2]);
            first = 0;
        }
    }
}

void sh_dump_geometry(FILE *f, const ph_world *w)
{
    const rb_model *md = ph_world_model(w);
    fprintf(f, "{\"robot\":\"%s\",\"file\":\"%s\",\"up\":\"y\",\"shapes\":[\n",
            md->name, md->file);
    for (int m = 0; m < md->n_mod; m++)
        for (int p = 0; p < mt_get(md->mod[m].type)->n_part; p++)
            sh_dump_part(f, w, m, p);
    fputs("],\n\"connectors\":[\n", f);
    sh_dump_connectors(f, w);
    fputs("]}\n", f);
}
