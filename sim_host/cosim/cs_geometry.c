/* cs_geometry: the GEOMETRY message from the robot model's polytopes. */
#include "cosim/cs_geometry.h"

#include <stdlib.h>

#define MAX_SHAPES (MT_MAX_PARTS * MT_MAX_SHAPES)

/* The message borrows the model's points; indices and row pointers live
 * here, one allocation for the whole message. */
typedef struct {
    gaitlearn_module_type_t types[MT_COUNT];
    gaitlearn_shape_t shapes[MT_COUNT][MAX_SHAPES];
    gaitlearn_connector_t conns[MT_COUNT][MT_MAX_CONNECTORS];
    double *rows[MT_COUNT][MAX_SHAPES][MT_POLY_MAX_PTS];
    int16_t index[MT_COUNT][MAX_SHAPES][MT_POLY_MAX_IDX];
    int8_t module_type[RB_MAX_MODULES];
    int slot[MT_COUNT]; /* mt_id -> index in types, or -1 */
} scratch;

static void add_shape(scratch *s, int k, int n, int part, const mt_poly *pl)
{
    gaitlearn_shape_t *sh = &s->shapes[k][n];
    for (int i = 0; i < pl->n_pts; i++)
        s->rows[k][n][i] = (double *)&pl->pts[3 * i];
    for (int i = 0; i < pl->n_poly_words; i++)
        s->index[k][n][i] = (int16_t)pl->polys[i];
    *sh = (gaitlearn_shape_t){.part = (int8_t)part, .n_points = (int16_t)pl->n_pts,
                              .point = s->rows[k][n], .n_index = (int16_t)pl->n_poly_words,
                              .index = s->index[k][n]};
}

/* Connectors in the frame of their part: parts are built with the module's
 * orientation, so the module-frame offset from the part origin is it. */
static void add_type(scratch *s, const rb_model *m, mt_id id, int k)
{
    const mt_type *t = mt_get(id);
    int n = 0;
    for (int p = 0; p < t->n_part; p++)
        for (int j = 0; j < t->part[p].n_shape; j++)
            add_shape(s, k, n++, p, &m->poly[id][p][j]);
    for (int c = 0; c < t->n_conn; c++) {
        const mt_connector *cn = &t->conn[c];
        const double *o = t->part[cn->part].pos;
        s->conns[k][c] = (gaitlearn_connector_t){
            .index = (int8_t)c, .part = (int8_t)cn->part, .male = (int8_t)cn->male,
            .position = {cn->pos[0] - o[0], cn->pos[1] - o[1], cn->pos[2] - o[2]}};
    }
    s->types[k] = (gaitlearn_module_type_t){
        .name = (char *)t->name, .n_parts = (int8_t)t->n_part, .n_shapes = (int8_t)n,
        .shapes = s->shapes[k], .n_connectors = (int8_t)t->n_conn, .connectors = s->conns[k]};
}

int cs_geometry_log(cs_bus *b, const rb_model *m, sh_err *err)
{
    scratch *s = calloc(1, sizeof *s);
    if (!s)
        return sh_err_set(err, "sim_host", 0, "out of memory");
    int n_types = 0;
    for (int t = 0; t < MT_COUNT; t++)
        s->slot[t] = -1;
    for (int i = 0; i < m->n_mod; i++) {
        mt_id id = m->mod[i].type;
        if (s->slot[id] < 0)
            add_type(s, m, id, s->slot[id] = n_types++);
        s->module_type[i] = (int8_t)s->slot[id];
    }
    gaitlearn_geometry_t g = {.sim_utime = 0, .robot = (char *)m->name, .n_types = (int8_t)n_types,
                              .types = s->types, .n_modules = m->n_mod,
                              .module_type = s->module_type};
    cs_bus_geometry(b, &g);
    free(s);
    return 0;
}
