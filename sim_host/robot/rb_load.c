/* rb_load: building the robot model: parse, place on the ground, validate
 * (one step per file, robot/rb_internal.h). */
#include "robot/rb_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_math.h"

static void rb_build_polys(rb_model *m)
{
    for (int t = 0; t < MT_COUNT; t++) {
        const mt_type *ty = mt_get((mt_id)t);
        for (int p = 0; p < ty->n_part; p++)
            for (int s = 0; s < ty->part[p].n_shape; s++)
                mt_poly_build(&ty->part[p].shape[s], &m->poly[t][p][s]);
    }
}

/* Shifts the robot so its lowest shape point touches the ground (y = 0) and
 * its first module sits above the origin: the lattice origin of a file then
 * does not matter, and every robot starts resting, not falling. */
static void rb_place_on_ground(rb_model *m)
{
    double low = 1e300;
    for (int i = 0; i < m->n_mod; i++) {
        const mt_type *t = mt_get(m->mod[i].type);
        for (int p = 0; p < t->n_part; p++) {
            double pos[3], R[9];
            rb_model_part_pose(m, i, p, pos, R);
            for (int s = 0; s < t->part[p].n_shape; s++) {
                const mt_poly *pl = &m->poly[m->mod[i].type][p][s];
                for (int v = 0; v < pl->n_pts; v++) {
                    double q[3];
                    sh_m3_mulv(q, R, &pl->pts[3 * v]);
                    if (q[1] + pos[1] < low)
                        low = q[1] + pos[1];
                }
            }
        }
    }
    double shift[3] = {-m->mod[0].pos[0], -low, -m->mod[0].pos[2]};
    for (int i = 0; i < m->n_mod; i++)
        sh_v3_add(m->mod[i].pos, m->mod[i].pos, shift);
}

static int rb_model_build(const char *file, const char *text, rb_model **out, sh_err *err)
{
    *out = NULL;
    if (strlen(file) >= sizeof(((rb_model *)0)->file))
        return sh_err_set(err, file, 0, "the path has %zu characters, more than %zu (fix: give a "
                          "shorter path)", strlen(file), sizeof(((rb_model *)0)->file) - 1);
    rb_model *m = calloc(1, sizeof *m);
    if (!m)
        return sh_err_set(err, file, 0, "out of memory (fix: free memory)");
    snprintf(m->file, sizeof m->file, "%s", file);
    rb_build_polys(m);
    if (rb_parse(m->file, text, m, err)) {
        free(m);
        return -1;
    }
    rb_place_on_ground(m);
    if (rb_check(m, err)) {
        free(m);
        return -1;
    }
    *out = m;
    return 0;
}

int rb_model_load(const char *file, rb_model **out, sh_err *err)
{
    return rb_model_build(file, NULL, out, err);
}

int rb_model_load_text(const char *name, const char *text, rb_model **out, sh_err *err)
{
    return rb_model_build(name, text, out, err);
}

void rb_model_free(rb_model *m)
{
    free(m);
}
