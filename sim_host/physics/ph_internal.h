/* ph_internal: the world's data, shared by the ph_*.c files only. */
#ifndef PH_INTERNAL_H
#define PH_INTERNAL_H

#include <ode/ode.h>

#include "physics/ph_world.h"

typedef struct {
    ph_mode mode;
    double value;
} ph_act;

typedef struct {
    ph_conn_state state;
    int peer_mod, peer_con; /* valid when CONNECTED or DISCONNECTING */
    dJointID joint;         /* on the male side only */
    double t_done;          /* when CONNECTING / DISCONNECTING finishes */
    double gap0;            /* m between the connection points at latching */
} ph_conn;

typedef struct {
    int part0;              /* index of part 0 in ph_world.part */
    dJointID hinge[MT_MAX_JOINTS]; /* NULL while both sides are one body */
    ph_act act[MT_MAX_JOINTS];
    double angle[MT_MAX_JOINTS];    /* unwrapped */
    double raw_prev[MT_MAX_JOINTS]; /* ODE angle at the previous step */
    ph_conn conn[MT_MAX_CONNECTORS];
} ph_mod;

/* A module part lives in an ODE body (its rigid group) at a fixed offset. */
typedef struct {
    int mod, index;
    int group;          /* index into ph_world.body */
    double off_pos[3];  /* part frame in the body frame */
    double off_R[9];
} ph_part;

/* A part's world state, kept while groups are rebuilt. */
typedef struct {
    double pos[3], R[9], v[3], w[3];
} ph_pstate;

#define PH_MAX_PARTS (RB_MAX_MODULES * MT_MAX_PARTS)
#define PH_MAX_GEOMS (PH_MAX_PARTS * MT_MAX_SHAPES)

struct ph_world {
    const rb_model *model;
    ph_profile prof;
    dWorldID world;
    dSpaceID space;             /* NULL with the sphere broad phase */
    dGeomID ground;
    dJointGroupID contacts;
    int n_part, n_body, n_geom;
    ph_part part[PH_MAX_PARTS];
    dBodyID body[PH_MAX_PARTS];
    dGeomID geom[PH_MAX_GEOMS];
    int geom_part[PH_MAX_GEOMS];
    int geom_mod[PH_MAX_GEOMS]; /* module of each geom, via dGeomGetData */
    int geom_kind[PH_MAX_GEOMS];      /* mt_shape_kind */
    double geom_pos[PH_MAX_GEOMS][3]; /* shape centre in the part frame */
    ph_pstate pstate[PH_MAX_PARTS]; /* scratch for regrouping */
    dTriMeshDataID tmdata[MT_COUNT][MT_MAX_PARTS][MT_MAX_SHAPES];
    int uf[PH_MAX_PARTS];           /* scratch union-find */
    double up_ref[PH_MAX_PARTS][3]; /* initial world up in each part frame */
    double pos_ref[PH_MAX_PARTS][3]; /* each part's position as built, world */
    double time;
    double fast_since;          /* when a body went over the speed limit, or -1 */
    int exploded;               /* over it for PH_EXPLODE_HOLD, and still */
    int glitches;               /* over-speed episodes that ended sooner */
    long n_pairs, n_contacts;   /* touching geom pairs and contacts, all steps */
    unsigned long ode_seed;     /* ODE's solver RNG, saved per world */
    dThreadingImplementationID threads; /* this world's own (ph_guard_internal.h) */
    char ode_error[300];        /* set when ODE failed in a step: broken */
    dContactGeom cbuf[PH_CONTACT_CAP];
    /* The sphere broad phase (ph_broad.c). */
    double bp_r[PH_MAX_GEOMS];     /* bounding radius about the geom origin */
    double bp_c[PH_MAX_GEOMS][3];  /* geom origins this step */
    int bp_order[PH_MAX_GEOMS];    /* geoms sorted along z */
    double bp_rmax;
    ph_mod mod[RB_MAX_MODULES];
};

/* ph_motor.c */
void ph_motor_apply(ph_world *w);
void ph_motor_track(ph_world *w);
/* ph_conn.c */
void ph_conn_init(ph_world *w);
void ph_conn_fix_initial(ph_world *w);
void ph_conn_update(ph_world *w);
int ph_conn_adjacent(const ph_world *w, int a, int b);
/* ph_contact.c */
void ph_contact_near(void *data, dGeomID a, dGeomID b);
/* ph_broad.c */
double ph_broad_radius(const mt_shape *s, const mt_poly *pl);
void ph_broad_init(ph_world *w);
/* Hands every pair that may touch to cb, as dSpaceCollide does. */
void ph_broad_collide(ph_world *w, void *data, dNearCallback *cb);
/* ph_group.c */
void ph_group_init(ph_world *w);
void ph_group_rebuild(ph_world *w);

static inline const ph_part *ph_part_of(const ph_world *w, int mod, int part)
{
    return &w->part[w->mod[mod].part0 + part];
}

static inline dBodyID ph_part_body(const ph_world *w, int mod, int part)
{
    return w->body[ph_part_of(w, mod, part)->group];
}

#endif
