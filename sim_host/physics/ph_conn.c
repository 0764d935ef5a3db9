/* ph_conn: the rigid mechanical connectors at run time. A latch holds two
 * parts rigidly: their rigid groups are merged into one body (ph_group), or,
 * in the fixed_joints profiles, an ODE fixed joint joins them. Connecting
 * takes MT_CONNECT_TIME of alignment forces (two points per connector pulled
 * together) and latches only if a free female connector is then in range
 * and facing; disconnecting releases after MT_DISCONNECT_TIME.
 * Both sides always know their peer, so the connection graph can be read
 * from either end. */
#include "physics/ph_internal.h"

#include "common/sh_math.h"

/* Distance along the normals of the second alignment point (USSR epsilon). */
#define PH_ALIGN_EPS 0.01

static ph_conn *ph_c(ph_world *w, int m, int c) { return &w->mod[m].conn[c]; }

static void ph_fix(ph_world *w, int m, int c)
{
    ph_conn *k = ph_c(w, m, c);
    const mt_type *tm = mt_get(w->model->mod[m].type);
    const mt_type *tp = mt_get(w->model->mod[k->peer_mod].type);
    k->joint = dJointCreateFixed(w->world, 0);
    dJointAttach(k->joint, ph_part_body(w, m, tm->conn[c].part),
                 ph_part_body(w, k->peer_mod, tp->conn[k->peer_con].part));
    dJointSetFixed(k->joint);
}

static void ph_mark(ph_world *w, int m, int c, int pm, int pc, double gap0)
{
    *ph_c(w, m, c) = (ph_conn){PH_CONN_CONNECTED, pm, pc, NULL, 0, gap0};
    *ph_c(w, pm, pc) = (ph_conn){PH_CONN_CONNECTED, m, c, NULL, 0, gap0};
}

static double ph_gap_now(const ph_world *w, int m, int c, int pm, int pc)
{
    double p[3], n[3], q[3], qn[3];
    ph_world_conn_world(w, m, c, p, n);
    ph_world_conn_world(w, pm, pc, q, qn);
    return sh_v3_dist(p, q);
}

static void ph_latch(ph_world *w, int m, int c, int pm, int pc)
{
    ph_mark(w, m, c, pm, pc, ph_gap_now(w, m, c, pm, pc));
    if (w->prof.fixed_joints)
        ph_fix(w, m, c);
    else
        ph_group_rebuild(w);
}

void ph_conn_init(ph_world *w)
{
    for (int i = 0; i < w->model->n_link; i++) {
        const rb_link *l = &w->model->link[i];
        double p[3], n[3], q[3], qn[3];
        rb_model_conn_world(w->model, l->mod[0], l->con[0], p, n);
        rb_model_conn_world(w->model, l->mod[1], l->con[1], q, qn);
        ph_mark(w, l->mod[0], l->con[0], l->mod[1], l->con[1], sh_v3_dist(p, q));
    }
}

void ph_conn_fix_initial(ph_world *w)
{
    for (int i = 0; i < w->model->n_link; i++)
        ph_fix(w, w->model->link[i].mod[0], w->model->link[i].con[0]);
}

int ph_conn_adjacent(const ph_world *w, int a, int b)
{
    const mt_type *t = mt_get(w->model->mod[a].type);
    for (int c = 0; c < t->n_conn; c++) {
        const ph_conn *k = &w->mod[a].conn[c];
        if ((k->state == PH_CONN_CONNECTED || k->state == PH_CONN_DISCONNECTING) &&
            k->peer_mod == b)
            return 1;
    }
    return 0;
}

/* Nearest free female connector of another module within range, or -1. */
static int ph_candidate(const ph_world *w, int m, int c, int *pc, double *dist)
{
    double p[3], n[3];
    ph_world_conn_world(w, m, c, p, n);
    int best = -1;
    *dist = MT_CONNECT_RANGE;
    for (int o = 0; o < w->model->n_mod; o++) {
        const mt_type *t = mt_get(w->model->mod[o].type);
        for (int k = 0; o != m && k < t->n_conn; k++) {
            if (t->conn[k].male || w->mod[o].conn[k].state != PH_CONN_FREE)
                continue;
            double q[3], qn[3];
            ph_world_conn_world(w, o, k, q, qn);
            double d = sh_v3_dist(p, q);
            if (d <= *dist) {
                *dist = d;
                best = o;
                *pc = k;
            }
        }
    }
    return best;
}

static void ph_pull(dBodyID a, dBodyID b, const double pa[3], const double pb[3])
{
    double d[3];
    sh_v3_sub(d, pb, pa);
    double len = sh_v3_norm(d);
    if (len < 1e-9)
        return;
    double f = sh_clamp(MT_ALIGN_FORCE * len / MT_ALIGN_RANGE, 0, MT_ALIGN_FORCE) / len;
    dBodyAddForceAtPos(a, f * d[0], f * d[1], f * d[2], pa[0], pa[1], pa[2]);
    dBodyAddForceAtPos(b, -f * d[0], -f * d[1], -f * d[2], pb[0], pb[1], pb[2]);
}

static void ph_align(ph_world *w, int m, int c, int o, int k)
{
    double p[3], n[3], q[3], qn[3], p2[3], q2[3];
    ph_world_conn_world(w, m, c, p, n);
    ph_world_conn_world(w, o, k, q, qn);
    dBodyID a = ph_part_body(w, m, mt_get(w->model->mod[m].type)->conn[c].part);
    dBodyID b = ph_part_body(w, o, mt_get(w->model->mod[o].type)->conn[k].part);
    ph_pull(a, b, p, q);
    for (int i = 0; i < 3; i++) {
        p2[i] = p[i] + PH_ALIGN_EPS * n[i];
        q2[i] = q[i] - PH_ALIGN_EPS * qn[i];
    }
    ph_pull(a, b, p2, q2);
}

static int ph_facing(const ph_world *w, int m, int c, int o, int k)
{
    double p[3], n[3], q[3], qn[3];
    ph_world_conn_world(w, m, c, p, n);
    ph_world_conn_world(w, o, k, q, qn);
    return -sh_v3_dot(n, qn) >= cos(MT_ALIGN_MAX_ANGLE);
}

static void ph_conn_connecting(ph_world *w, int m, int c)
{
    int pc = -1;
    double d;
    int o = ph_candidate(w, m, c, &pc, &d);
    if (w->time + 1e-9 < ph_c(w, m, c)->t_done) {
        if (o >= 0 && d <= MT_ALIGN_RANGE)
            ph_align(w, m, c, o, pc);
        return;
    }
    if (o >= 0 && ph_facing(w, m, c, o, pc))
        ph_latch(w, m, c, o, pc);
    else
        ph_c(w, m, c)->state = PH_CONN_FREE;
}

static void ph_conn_disconnecting(ph_world *w, int m, int c)
{
    ph_conn *k = ph_c(w, m, c);
    if (w->time + 1e-9 < k->t_done)
        return;
    if (k->joint)
        dJointDestroy(k->joint);
    ph_c(w, k->peer_mod, k->peer_con)->state = PH_CONN_FREE;
    *k = (ph_conn){PH_CONN_FREE, 0, 0, NULL, 0, 0};
    if (!w->prof.fixed_joints)
        ph_group_rebuild(w);
}

void ph_conn_update(ph_world *w)
{
    for (int m = 0; m < w->model->n_mod; m++) {
        const mt_type *t = mt_get(w->model->mod[m].type);
        for (int c = 0; c < t->n_conn; c++) {
            if (!t->conn[c].male)
                continue;
            if (w->mod[m].conn[c].state == PH_CONN_CONNECTING)
                ph_conn_connecting(w, m, c);
            else if (w->mod[m].conn[c].state == PH_CONN_DISCONNECTING)
                ph_conn_disconnecting(w, m, c);
        }
    }
}

static int ph_conn_male(const ph_world *w, int m, int c, sh_err *err)
{
    const rb_model *md = w->model;
    if (m < 0 || m >= md->n_mod || c < 0 || c >= mt_get(md->mod[m].type)->n_conn)
        return sh_err_set(err, md->file, 0, "no connector %d on module %d (fix: "
                          "use a valid module and connector index)", c, m);
    if (!mt_get(md->mod[m].type)->conn[c].male)
        return sh_err_set(err, md->file, 0, "connector %s.%d is female; only "
                          "the male side connects or disconnects (fix: command "
                          "the male end)", md->mod[m].name, c);
    return 0;
}

int ph_world_connect(ph_world *w, int m, int c, sh_err *err)
{
    if (ph_conn_male(w, m, c, err))
        return -1;
    ph_conn *k = ph_c(w, m, c);
    if (k->state != PH_CONN_FREE)
        return sh_err_set(err, w->model->file, 0, "connector %s.%d is busy or "
                          "connected (fix: wait, or disconnect first)",
                          w->model->mod[m].name, c);
    k->state = PH_CONN_CONNECTING;
    k->t_done = w->time + MT_CONNECT_TIME;
    return 0;
}

int ph_world_disconnect(ph_world *w, int m, int c, sh_err *err)
{
    if (ph_conn_male(w, m, c, err))
        return -1;
    ph_conn *k = ph_c(w, m, c);
    if (k->state != PH_CONN_CONNECTED)
        return sh_err_set(err, w->model->file, 0, "connector %s.%d is not "
                          "connected (fix: only disconnect a latched connector)",
                          w->model->mod[m].name, c);
    k->state = PH_CONN_DISCONNECTING;
    k->t_done = w->time + MT_DISCONNECT_TIME;
    return 0;
}

ph_conn_state ph_world_conn_state(const ph_world *w, int m, int c)
{
    return w->mod[m].conn[c].state;
}

int ph_world_attached(const ph_world *w, int m, int c, int *pm, int *pc)
{
    const ph_conn *k = &w->mod[m].conn[c];
    if (k->state != PH_CONN_CONNECTED && k->state != PH_CONN_DISCONNECTING)
        return 0;
    if (pm)
        *pm = k->peer_mod;
    if (pc)
        *pc = k->peer_con;
    return 1;
}

int ph_world_n_connections(const ph_world *w)
{
    int n = 0;
    for (int m = 0; m < w->model->n_mod; m++)
        for (int c = 0; c < mt_get(w->model->mod[m].type)->n_conn; c++)
            n += mt_get(w->model->mod[m].type)->conn[c].male &&
                 ph_world_attached(w, m, c, NULL, NULL);
    return n;
}

double ph_world_max_latch_gap(const ph_world *w)
{
    double worst = 0;
    for (int m = 0; m < w->model->n_mod; m++) {
        const mt_type *t = mt_get(w->model->mod[m].type);
        for (int c = 0; c < t->n_conn; c++) {
            const ph_conn *k = &w->mod[m].conn[c];
            if (!t->conn[c].male || !ph_world_attached(w, m, c, NULL, NULL))
                continue;
            double d = fabs(ph_gap_now(w, m, c, k->peer_mod, k->peer_con) - k->gap0);
            worst = d > worst ? d : worst;
        }
    }
    return worst;
}
