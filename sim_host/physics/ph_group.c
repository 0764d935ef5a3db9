/* ph_group: rigid groups. Parts latched to each other are merged into one
 * ODE body (unless the profile asks for USSR's fixed joints): a fixed joint
 * costs solver rows and, under quickstep, drifts by millimetres; one body
 * cannot drift and a chain of N ATRONs needs about N+1 bodies instead of 2N.
 * Groups are rebuilt whenever a latch closes or opens, keeping every part's
 * pose and velocity; hinges between parts of one body are dropped (the loop
 * locks them) and re-created, with their angle carried over. */
#include "physics/ph_internal.h"

#include "common/sh_math.h"
#include "module/mt_poly.h"

static void ph_rot_to_ode(const double R[9], dMatrix3 o)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            o[4 * i + j] = R[3 * i + j];
        o[4 * i + 3] = 0;
    }
}

static void ph_transpose(double o[9], const double R[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            o[3 * i + j] = R[3 * j + i];
}

/* World state of every part from the current bodies. */
static void ph_group_save(ph_world *w)
{
    for (int i = 0; i < w->n_part; i++) {
        ph_pstate *s = &w->pstate[i];
        const ph_part *p = &w->part[i];
        dBodyID b = w->body[p->group];
        const dReal *bp = dBodyGetPosition(b), *bR = dBodyGetRotation(b),
                    *bv = dBodyGetLinearVel(b), *bw = dBodyGetAngularVel(b);
        double R[9], r[3], wr[3], om[3] = {bw[0], bw[1], bw[2]};
        for (int k = 0; k < 9; k++)
            R[k] = bR[4 * (k / 3) + k % 3];
        sh_m3_mulv(r, R, p->off_pos);
        sh_v3_set(s->pos, bp[0] + r[0], bp[1] + r[1], bp[2] + r[2]);
        sh_m3_mul(s->R, R, p->off_R);
        sh_v3_cross(wr, om, r);
        sh_v3_set(s->v, bv[0] + wr[0], bv[1] + wr[1], bv[2] + wr[2]);
        sh_v3_set(s->w, om[0], om[1], om[2]);
    }
}

static int ph_uf_find(int *uf, int i)
{
    while (uf[i] != i) {
        uf[i] = uf[uf[i]];
        i = uf[i];
    }
    return i;
}

/* Union of parts joined by a latch (connected or still disconnecting). */
static void ph_group_partition(ph_world *w)
{
    for (int i = 0; i < w->n_part; i++)
        w->uf[i] = i;
    for (int m = 0; !w->prof.fixed_joints && m < w->model->n_mod; m++) {
        const mt_type *t = mt_get(w->model->mod[m].type);
        for (int c = 0; c < t->n_conn; c++) {
            const ph_conn *k = &w->mod[m].conn[c];
            if (!t->conn[c].male || (k->state != PH_CONN_CONNECTED &&
                                     k->state != PH_CONN_DISCONNECTING))
                continue;
            const mt_type *pt = mt_get(w->model->mod[k->peer_mod].type);
            int a = w->mod[m].part0 + t->conn[c].part;
            int b = w->mod[k->peer_mod].part0 + pt->conn[k->peer_con].part;
            w->uf[ph_uf_find(w->uf, a)] = ph_uf_find(w->uf, b);
        }
    }
    w->n_body = 0;
    for (int i = 0; i < w->n_part; i++)
        w->part[i].group = -1;
    for (int i = 0; i < w->n_part; i++) {
        int root = ph_uf_find(w->uf, i);
        if (w->part[root].group < 0)
            w->part[root].group = w->n_body++;
        w->part[i].group = w->part[root].group;
    }
}

/* A part's mass and principal inertia under the profile: ours, or as USSR's
 * code left them (box_inertia for ATRON, mtran_masses for M-TRAN). */
static double ph_part_props(const ph_world *w, int i, const double **inertia)
{
    const ph_part *p = &w->part[i];
    mt_id type = w->model->mod[p->mod].type;
    const mt_part *mp = &mt_get(type)->part[p->index];
    int ussr = type == MT_MTRAN ? w->prof.mtran_masses : w->prof.box_inertia;
    *inertia = ussr ? mp->ussr_inertia : mp->inertia;
    return type == MT_MTRAN && ussr ? mp->ussr_mass : mp->mass;
}

static void ph_part_mass(const ph_world *w, int i, dMass *out)
{
    const ph_part *p = &w->part[i];
    const double *I;
    double mass = ph_part_props(w, i, &I);
    dMatrix3 o;
    dMassSetParameters(out, mass, 0, 0, 0, I[0], I[1], I[2], 0, 0, 0);
    ph_rot_to_ode(p->off_R, o);
    dMassRotate(out, o);
    dMassTranslate(out, p->off_pos[0], p->off_pos[1], p->off_pos[2]);
}

/* One body per group: origin at the group's centre of mass, axes of its
 * first part, momentum-conserving linear velocity. */
static void ph_group_body(ph_world *w, int g)
{
    double M = 0, com[3] = {0, 0, 0}, v[3] = {0, 0, 0}, Rg[9], Rt[9];
    int first = -1;
    for (int i = 0; i < w->n_part; i++) {
        if (w->part[i].group != g)
            continue;
        const double *I;
        double m = ph_part_props(w, i, &I);
        first = first < 0 ? i : first;
        M += m;
        for (int k = 0; k < 3; k++) {
            com[k] += m * w->pstate[i].pos[k];
            v[k] += m * w->pstate[i].v[k];
        }
    }
    for (int k = 0; k < 3; k++) {
        com[k] /= M;
        v[k] /= M;
    }
    for (int k = 0; k < 9; k++)
        Rg[k] = w->pstate[first].R[k];
    ph_transpose(Rt, Rg);
    dMass total, pm;
    dMassSetZero(&total);
    for (int i = 0; i < w->n_part; i++) {
        if (w->part[i].group != g)
            continue;
        double d[3];
        sh_v3_sub(d, w->pstate[i].pos, com);
        sh_m3_mulv(w->part[i].off_pos, Rt, d);
        sh_m3_mul(w->part[i].off_R, Rt, w->pstate[i].R);
        ph_part_mass(w, i, &pm);
        dMassAdd(&total, &pm);
    }
    total.c[0] = total.c[1] = total.c[2] = 0; /* origin is the COM */
    dBodyID b = dBodyCreate(w->world);
    dMatrix3 o;
    ph_rot_to_ode(Rg, o);
    dBodySetPosition(b, com[0], com[1], com[2]);
    dBodySetRotation(b, o);
    dBodySetMass(b, &total);
    dBodySetLinearVel(b, v[0], v[1], v[2]);
    const double *om = w->pstate[first].w;
    dBodySetAngularVel(b, om[0], om[1], om[2]);
    w->body[g] = b;
}

static void ph_group_geoms(ph_world *w)
{
    for (int gi = 0; gi < w->n_geom; gi++) {
        const ph_part *p = &w->part[w->geom_part[gi]];
        dGeomID g = w->geom[gi];
        dGeomSetBody(g, w->body[p->group]);
        double sp[3] = {0, 0, 0}, sR[9], pos[3], R[9];
        sh_m3_identity(sR);
        int kind = w->geom_kind[gi];
        if (kind == MT_SHAPE_BOX || kind == MT_SHAPE_CYLINDER)
            for (int k = 0; k < 3; k++)
                sp[k] = w->geom_pos[gi][k];
        if (kind == MT_SHAPE_CYLINDER)
            sh_m3_axis(sR, 0, -SH_PI / 2); /* ODE cylinders run along z */
        sh_m3_mulv(pos, p->off_R, sp);
        sh_v3_add(pos, pos, p->off_pos);
        sh_m3_mul(R, p->off_R, sR);
        dMatrix3 o;
        ph_rot_to_ode(R, o);
        dGeomSetOffsetPosition(g, pos[0], pos[1], pos[2]);
        dGeomSetOffsetRotation(g, o);
    }
}

static void ph_group_hinge(ph_world *w, int m, int j)
{
    const rb_module *md = &w->model->mod[m];
    const mt_type *t = mt_get(md->type);
    const mt_joint *jt = &t->joint[j];
    const ph_part *pp = ph_part_of(w, m, jt->parent), *cp = ph_part_of(w, m, jt->child);
    ph_mod *pm = &w->mod[m];
    pm->hinge[j] = NULL;
    pm->raw_prev[j] = 0;
    if (pp->group == cp->group)
        return;
    const ph_pstate *ps = &w->pstate[pm->part0 + jt->parent];
    double a[3], ax[3], rel[3];
    sh_v3_sub(rel, jt->anchor, t->part[jt->parent].pos);
    sh_m3_mulv(a, ps->R, rel);
    sh_v3_add(a, a, ps->pos);
    sh_m3_mulv(ax, ps->R, jt->axis);
    dJointID h = dJointCreateHinge(w->world, 0);
    /* ODE measures body1 relative to body2: the child goes first so the
     * angle is the child's rotation relative to the parent. */
    dJointAttach(h, w->body[cp->group], w->body[pp->group]);
    dJointSetHingeAnchor(h, a[0], a[1], a[2]);
    dJointSetHingeAxis(h, ax[0], ax[1], ax[2]);
    if (jt->limited) {
        /* ODE's zero is the configuration now, so shift the stops; ODE
         * ignores stops outside [-pi, pi]. */
        dJointSetHingeParam(h, dParamLoStop,
                            sh_clamp(jt->lo - pm->angle[j], -SH_PI, SH_PI));
        dJointSetHingeParam(h, dParamHiStop,
                            sh_clamp(jt->hi - pm->angle[j], -SH_PI, SH_PI));
        dJointSetHingeParam(h, dParamStopERP, w->prof.erp);
        dJointSetHingeParam(h, dParamStopCFM, w->prof.cfm);
        /* ODE over-pushes for one step when a motor leaves a stop (its
         * docs' 'jumping'): a block hit 285 rad/s; 0.1 as ODE advises. */
        dJointSetHingeParam(h, dParamFudgeFactor, 0.1);
    }
    pm->hinge[j] = h;
}

static void ph_group_build(ph_world *w)
{
    ph_group_partition(w);
    for (int g = 0; g < w->n_body; g++)
        ph_group_body(w, g);
    ph_group_geoms(w);
    for (int m = 0; m < w->model->n_mod; m++)
        for (int j = 0; j < mt_get(w->model->mod[m].type)->n_joint; j++)
            ph_group_hinge(w, m, j);
}

void ph_group_init(ph_world *w)
{
    for (int i = 0; i < w->n_part; i++) {
        ph_pstate *s = &w->pstate[i];
        rb_model_part_pose(w->model, w->part[i].mod, w->part[i].index, s->pos, s->R);
        sh_v3_set(s->v, 0, 0, 0);
        sh_v3_set(s->w, 0, 0, 0);
    }
    ph_group_build(w);
}

void ph_group_rebuild(ph_world *w)
{
    ph_group_save(w);
    for (int m = 0; m < w->model->n_mod; m++)
        for (int j = 0; j < mt_get(w->model->mod[m].type)->n_joint; j++)
            if (w->mod[m].hinge[j])
                dJointDestroy(w->mod[m].hinge[j]);
    for (int g = 0; g < w->n_body; g++)
        dBodyDestroy(w->body[g]);
    ph_group_build(w);
}
