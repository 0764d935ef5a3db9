/* rb_model: read-only queries of the immutable robot model (rb_load.c
 * builds it). */
#include "robot/rb_model.h"

#include <string.h>

#include "common/sh_math.h"

int rb_model_find(const rb_model *m, const char *name)
{
    for (int i = 0; i < m->n_mod; i++)
        if (strcmp(m->mod[i].name, name) == 0)
            return i;
    return -1;
}

void rb_model_part_pose(const rb_model *m, int mod, int part, double pos[3],
                        double R[9])
{
    const rb_module *md = &m->mod[mod];
    const mt_part *p = &mt_get(md->type)->part[part];
    sh_m3_mulv(pos, md->R, p->pos);
    sh_v3_add(pos, pos, md->pos);
    for (int k = 0; k < 9; k++)
        R[k] = md->R[k];
}

void rb_model_conn_world(const rb_model *m, int mod, int con, double pos[3],
                         double normal[3])
{
    const rb_module *md = &m->mod[mod];
    const mt_connector *c = &mt_get(md->type)->conn[con];
    sh_m3_mulv(pos, md->R, c->pos);
    sh_v3_add(pos, pos, md->pos);
    sh_m3_mulv(normal, md->R, c->normal);
}

double rb_model_mass(const rb_model *m)
{
    double total = 0;
    for (int i = 0; i < m->n_mod; i++) {
        const mt_type *t = mt_get(m->mod[i].type);
        for (int p = 0; p < t->n_part; p++)
            total += t->part[p].mass;
    }
    return total;
}
