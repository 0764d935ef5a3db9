/* ph_pose: where the world's modules, parts and connectors are now. Read by
 * the step loop, the connectors and the host; it reads only the world's
 * data (ph_internal.h). */
#include "physics/ph_internal.h"

#include "common/sh_math.h"

static void ph_from_ode_rot(const dReal *o, double R[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = o[4 * i + j];
}

double ph_world_joint_angle(const ph_world *w, int mod, int joint)
{
    return w->mod[mod].angle[joint];
}

void ph_world_com(const ph_world *w, double out[3])
{
    double sum[3] = {0, 0, 0}, mass = 0;
    for (int i = 0; i < w->n_body; i++) {
        dMass ms;
        dBodyGetMass(w->body[i], &ms);
        const dReal *p = dBodyGetPosition(w->body[i]);
        for (int k = 0; k < 3; k++)
            sum[k] += ms.mass * p[k];
        mass += ms.mass;
    }
    for (int k = 0; k < 3; k++)
        out[k] = sum[k] / mass;
}

void ph_world_part_pose(const ph_world *w, int mod, int part, double pos[3],
                        double R[9])
{
    const ph_part *pt = ph_part_of(w, mod, part);
    dBodyID b = w->body[pt->group];
    const dReal *p = dBodyGetPosition(b);
    double bR[9], off[3];
    ph_from_ode_rot(dBodyGetRotation(b), bR);
    sh_m3_mulv(off, bR, pt->off_pos);
    sh_v3_set(pos, p[0] + off[0], p[1] + off[1], p[2] + off[2]);
    sh_m3_mul(R, bR, pt->off_R);
}

void ph_world_module_pose(const ph_world *w, int mod, double pos[3], double R[9])
{
    const mt_part *p0 = &mt_get(w->model->mod[mod].type)->part[0];
    double off[3];
    ph_world_part_pose(w, mod, 0, pos, R);
    sh_m3_mulv(off, R, p0->pos);
    sh_v3_sub(pos, pos, off);
}

void ph_world_conn_world(const ph_world *w, int mod, int con, double pos[3],
                         double normal[3])
{
    const mt_type *t = mt_get(w->model->mod[mod].type);
    const mt_connector *c = &t->conn[con];
    double bp[3], R[9], local[3];
    ph_world_part_pose(w, mod, c->part, bp, R);
    sh_v3_sub(local, c->pos, t->part[c->part].pos);
    sh_m3_mulv(pos, R, local);
    sh_v3_add(pos, pos, bp);
    sh_m3_mulv(normal, R, c->normal);
}
