/* ph_state: the world's mutable state as plain bytes, for a co-simulation
 * master's rollback (the physics FMU's FMU states, physics_fmu/).
 *
 * What a world carries from one step to the next: every body's pose and
 * velocities, each joint's command and unwrapped angle, the connectors,
 * the solver's RNG, the speed tracker and contact counters, and the sphere
 * broad phase's order (its insertion sort starts from the last one).
 * Contacts are made afresh every step, hinge motor settings are set every
 * step from the commands, and the force accumulators are empty between
 * steps, so nothing else is needed.  The bytes hold no pointer: a state
 * restores into any world built from the same model and profile, in any
 * process. */
#include "physics/ph_internal.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PH_STATE_MAGIC 0x50485354u  /* "PHST" */
#define PH_STATE_BROKEN 0x50484252u /* "PHBR": saved from a broken world */

typedef struct {
    uint32_t magic;
    int32_t n_mod, n_part, n_body, n_geom, pad;
    double time, fast_since;
    int32_t exploded, glitches;
    long n_pairs, n_contacts;
    unsigned long ode_seed;
} ph_state_head;

typedef struct {
    double pos[3], q[4], v[3], w[3];
} ph_state_body;

typedef struct {
    int32_t mode[MT_MAX_JOINTS];
    double value[MT_MAX_JOINTS], angle[MT_MAX_JOINTS], raw_prev[MT_MAX_JOINTS];
    int32_t state[MT_MAX_CONNECTORS], peer_mod[MT_MAX_CONNECTORS], peer_con[MT_MAX_CONNECTORS];
    double t_done[MT_MAX_CONNECTORS], gap0[MT_MAX_CONNECTORS];
} ph_state_mod;

static size_t ph_state_bytes(int n_mod, int n_part, int n_body, int n_geom)
{
    return sizeof(ph_state_head) + (size_t)n_body * sizeof(ph_state_body) +
           (size_t)n_mod * sizeof(ph_state_mod) + (size_t)n_part * sizeof(int32_t) +
           (size_t)n_geom * sizeof(int32_t);
}

size_t ph_world_state_size(const ph_world *w)
{
    return ph_state_bytes(w->model->n_mod, w->n_part, w->n_body, w->n_geom);
}

static void ph_state_put_mod(const ph_mod *m, ph_state_mod *s)
{
    memset(s, 0, sizeof *s);
    for (int j = 0; j < MT_MAX_JOINTS; j++) {
        s->mode[j] = (int32_t)m->act[j].mode;
        s->value[j] = m->act[j].value;
        s->angle[j] = m->angle[j];
        s->raw_prev[j] = m->raw_prev[j];
    }
    for (int c = 0; c < MT_MAX_CONNECTORS; c++) {
        s->state[c] = (int32_t)m->conn[c].state;
        s->peer_mod[c] = m->conn[c].peer_mod;
        s->peer_con[c] = m->conn[c].peer_con;
        s->t_done[c] = m->conn[c].t_done;
        s->gap0[c] = m->conn[c].gap0;
    }
}

/* What to hand dBodySetQuaternion so that the body gets exactly q back.
 * ODE normalises the quaternion it is given, and normalising the one its
 * step left may move it by an ulp (measured: 4 of the crawler's 8 bodies
 * after 2 s), enough for a restored trajectory to part from the saved one.
 * So look for a preimage among q scaled by 1 + k 2^-52, |k| <= PH_QUAT_TRIES
 * (found for about 99 % of quaternions); failing that, snap the body to
 * the fixed point of normalising (the body moves by an ulp or two, and the
 * saved and the live world go on from the same orientation).  Leaves the
 * body as it was, or snapped. */
#define PH_QUAT_TRIES 4096
static void ph_state_quat(dBodyID b, double out[4])
{
    double q[4], c[4];
    memcpy(q, dBodyGetQuaternion(b), sizeof q);
    for (int k = 0; k <= PH_QUAT_TRIES; k++)
        for (int sgn = 1; sgn >= (k ? -1 : 1); sgn -= 2) {
            double f = 1.0 + sgn * k * 0x1p-52;
            for (int i = 0; i < 4; i++)
                c[i] = q[i] * f;
            dBodySetQuaternion(b, c);
            if (memcmp(dBodyGetQuaternion(b), q, sizeof q) == 0) {
                memcpy(out, c, sizeof c);
                return;
            }
        }
    dBodySetQuaternion(b, q);
    for (int n = 0; n < 16; n++) {
        memcpy(c, dBodyGetQuaternion(b), sizeof c);
        dBodySetQuaternion(b, c);
        if (memcmp(dBodyGetQuaternion(b), c, sizeof c) == 0)
            break;
    }
    memcpy(out, dBodyGetQuaternion(b), sizeof c);
}

void ph_world_state_save(ph_world *w, void *buf)
{
    unsigned char *p = buf;
    ph_state_head h;
    memset(&h, 0, sizeof h);
    h = (ph_state_head){PH_STATE_MAGIC, w->model->n_mod, w->n_part, w->n_body, w->n_geom, 0,
                        w->time, w->fast_since, w->exploded, w->glitches, w->n_pairs,
                        w->n_contacts, w->ode_seed};
    if (w->ode_error[0]) {
        /* Nothing of a broken world is touched (ph_guard_internal.h). */
        memset(buf, 0, ph_world_state_size(w));
        h.magic = PH_STATE_BROKEN;
        memcpy(p, &h, sizeof h);
        return;
    }
    memcpy(p, &h, sizeof h);
    p += sizeof h;
    for (int i = 0; i < w->n_body; i++, p += sizeof(ph_state_body)) {
        ph_state_body b;
        dBodyID id = w->body[i];
        memcpy(b.pos, dBodyGetPosition(id), sizeof b.pos);
        ph_state_quat(id, b.q);
        memcpy(b.v, dBodyGetLinearVel(id), sizeof b.v);
        memcpy(b.w, dBodyGetAngularVel(id), sizeof b.w);
        memcpy(p, &b, sizeof b);
    }
    for (int m = 0; m < w->model->n_mod; m++, p += sizeof(ph_state_mod)) {
        ph_state_mod s;
        ph_state_put_mod(&w->mod[m], &s);
        memcpy(p, &s, sizeof s);
    }
    for (int i = 0; i < w->n_part; i++, p += sizeof(int32_t)) {
        int32_t g = w->part[i].group;
        memcpy(p, &g, sizeof g);
    }
    for (int i = 0; i < w->n_geom; i++, p += sizeof(int32_t)) {
        int32_t o = w->bp_order[i];
        memcpy(p, &o, sizeof o);
    }
}

static int ph_state_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* The checks of ph_world_state_restore, before anything changes. */
static const char *ph_state_bad(const ph_world *w, const unsigned char *p, size_t n)
{
    ph_state_head h;
    if (n < sizeof h)
        return "too short for a physics state";
    memcpy(&h, p, sizeof h);
    if (h.magic == PH_STATE_BROKEN)
        return "saved from a world broken by an ODE error";
    if (h.magic != PH_STATE_MAGIC)
        return "not a physics state";
    if (h.n_mod != w->model->n_mod || h.n_part != w->n_part || h.n_geom != w->n_geom)
        return "saved from a world of another robot";
    if (h.n_body != w->n_body || n != ph_world_state_size(w))
        return "saved with other latches (another grouping of the parts into bodies)";
    if (!isfinite(h.time) || !isfinite(h.fast_since) || (h.exploded != 0 && h.exploded != 1) ||
        h.glitches < 0 || h.n_pairs < 0 || h.n_contacts < 0)
        return "its time, speed tracker or counters are out of range";
    p += sizeof h;
    for (int i = 0; i < w->n_body; i++, p += sizeof(ph_state_body)) {
        ph_state_body b;
        memcpy(&b, p, sizeof b);
        if (!ph_state_finite(&b.pos[0], 13))
            return "a body's pose or velocity is not finite";
    }
    for (int m = 0; m < w->model->n_mod; m++, p += sizeof(ph_state_mod)) {
        ph_state_mod s, now;
        memcpy(&s, p, sizeof s);
        ph_state_put_mod(&w->mod[m], &now);
        for (int j = 0; j < MT_MAX_JOINTS; j++)
            if ((s.mode[j] != PH_MODE_VELOCITY && s.mode[j] != PH_MODE_POSITION) ||
                !isfinite(s.value[j]) || !isfinite(s.angle[j]) || !isfinite(s.raw_prev[j]))
                return "a joint's command or angle is out of range";
        if (memcmp(s.state, now.state, sizeof s.state) || memcmp(s.peer_mod, now.peer_mod, sizeof s.peer_mod) ||
            memcmp(s.peer_con, now.peer_con, sizeof s.peer_con))
            return "saved with other latches (the connection graph differs)";
    }
    for (int i = 0; i < w->n_part; i++, p += sizeof(int32_t)) {
        int32_t g;
        memcpy(&g, p, sizeof g);
        if (g != w->part[i].group)
            return "saved with other latches (another grouping of the parts into bodies)";
    }
    unsigned char seen[PH_MAX_GEOMS] = {0};
    for (int i = 0; i < w->n_geom; i++, p += sizeof(int32_t)) {
        int32_t o;
        memcpy(&o, p, sizeof o);
        if (o < 0 || o >= w->n_geom || seen[o]++)
            return "its broad-phase order is no permutation of the geoms";
    }
    return NULL;
}

int ph_world_state_check(const ph_world *w, const void *buf, size_t n, sh_err *err)
{
    const char *bad = ph_state_bad(w, buf, n);
    if (bad)
        return sh_err_set(err, w->model->file, 0, "physics state refused: %s (fix: restore a "
                          "state saved from a world of this robot and profile)", bad);
    return 0;
}

int ph_world_state_restore(ph_world *w, const void *buf, size_t n, sh_err *err)
{
    if (w->ode_error[0])
        return sh_err_set(err, w->model->file, 0, "the world is broken by an ODE error (%s) and "
                          "cannot be restored (fix: build a new world)", w->ode_error);
    if (ph_world_state_check(w, buf, n, err))
        return -1;
    const unsigned char *p = buf;
    ph_state_head h;
    memcpy(&h, p, sizeof h);
    p += sizeof h;
    w->time = h.time;
    w->fast_since = h.fast_since;
    w->exploded = h.exploded;
    w->glitches = h.glitches;
    w->n_pairs = h.n_pairs;
    w->n_contacts = h.n_contacts;
    w->ode_seed = h.ode_seed;
    for (int i = 0; i < w->n_body; i++, p += sizeof(ph_state_body)) {
        ph_state_body b;
        memcpy(&b, p, sizeof b);
        dBodyID id = w->body[i];
        dBodySetPosition(id, b.pos[0], b.pos[1], b.pos[2]);
        dBodySetQuaternion(id, b.q);
        dBodySetLinearVel(id, b.v[0], b.v[1], b.v[2]);
        dBodySetAngularVel(id, b.w[0], b.w[1], b.w[2]);
    }
    for (int m = 0; m < w->model->n_mod; m++, p += sizeof(ph_state_mod)) {
        ph_state_mod s;
        memcpy(&s, p, sizeof s);
        for (int j = 0; j < MT_MAX_JOINTS; j++) {
            w->mod[m].act[j] = (ph_act){(ph_mode)s.mode[j], s.value[j]};
            w->mod[m].angle[j] = s.angle[j];
            w->mod[m].raw_prev[j] = s.raw_prev[j];
        }
        for (int c = 0; c < MT_MAX_CONNECTORS; c++) {
            w->mod[m].conn[c].t_done = s.t_done[c];
            w->mod[m].conn[c].gap0 = s.gap0[c];
        }
    }
    p += (size_t)w->n_part * sizeof(int32_t);
    for (int i = 0; i < w->n_geom; i++, p += sizeof(int32_t)) {
        int32_t o;
        memcpy(&o, p, sizeof o);
        w->bp_order[i] = o;
    }
    return 0;
}
