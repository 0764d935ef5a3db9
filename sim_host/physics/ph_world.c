/* ph_world: building the ODE world from the model, the step loop and the
 * health readouts. Poses, motors, connectors and contacts live in their own
 * files. */
#include "physics/ph_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_fit.h"
#include "common/sh_math.h"
#include "module/mt_poly.h"
#include "physics/ph_guard_internal.h"

/* ODE is built in double precision here (Debian libode-dev), so the model's
 * double arrays can be handed to ODE directly. */
typedef char ph_assert_double[sizeof(dReal) == sizeof(double) ? 1 : -1];
typedef char ph_assert_index[sizeof(dTriIndex) == sizeof(unsigned) ? 1 : -1];

/* The same dome as an ODE trimesh (one mesh per module type and part). */
static dGeomID ph_make_trimesh(ph_world *w, dTriMeshDataID *data,
                               const mt_poly *pl)
{
    if (!*data) {
        *data = dGeomTriMeshDataCreate();
        dGeomTriMeshDataBuildDouble(*data, pl->pts, 3 * sizeof(double),
                                    pl->n_pts, pl->tris, pl->n_tri_idx,
                                    3 * sizeof(unsigned));
    }
    return dCreateTriMesh(w->space, *data, NULL, NULL, NULL);
}

static dGeomID ph_make_geom(ph_world *w, const mt_shape *s, const mt_poly *pl,
                            dTriMeshDataID *data)
{
    switch (s->kind) {
    case MT_SHAPE_DOME_NORTH:
    case MT_SHAPE_DOME_SOUTH:
        if (w->prof.dome_trimesh)
            return ph_make_trimesh(w, data, pl);
        /* ODE keeps the pointers: the model outlives the world. */
        return dCreateConvex(w->space, (dReal *)pl->planes, (unsigned)pl->n_faces,
                             (dReal *)pl->pts, (unsigned)pl->n_pts,
                             (unsigned *)pl->polys);
    case MT_SHAPE_BOX:
        return dCreateBox(w->space, 2 * s->size[0], 2 * s->size[1],
                          2 * s->size[2]);
    case MT_SHAPE_CYLINDER:
        return dCreateCylinder(w->space, s->size[0], 2 * s->size[1]);
    }
    return NULL;
}

/* Parts and their geoms; bodies come from ph_group. */
static void ph_add_parts(ph_world *w, int mod)
{
    const rb_module *md = &w->model->mod[mod];
    const mt_type *t = mt_get(md->type);
    w->mod[mod].part0 = w->n_part;
    for (int p = 0; p < t->n_part; p++) {
        w->part[w->n_part] = (ph_part){.mod = mod, .index = p};
        for (int si = 0; si < t->part[p].n_shape; si++) {
            const mt_shape *s = &t->part[p].shape[si];
            int gi = w->n_geom++;
            w->geom[gi] = ph_make_geom(w, s, &w->model->poly[md->type][p][si],
                                       &w->tmdata[md->type][p][si]);
            w->geom_part[gi] = w->n_part;
            w->geom_mod[gi] = mod;
            w->geom_kind[gi] = (int)s->kind;
            sh_v3_set(w->geom_pos[gi], s->pos[0], s->pos[1], s->pos[2]);
            dGeomSetData(w->geom[gi], &w->geom_mod[gi]);
            w->bp_r[gi] = ph_broad_radius(s, &w->model->poly[md->type][p][si]);
        }
        w->n_part++;
    }
    for (int j = 0; j < t->n_joint; j++) {
        w->mod[mod].act[j] = (ph_act){PH_MODE_POSITION, md->pose[j]};
        w->mod[mod].angle[j] = 0;
    }
}

/* The broad phase. SAP sorts along the robots' long axis (z: the
 * millipedes are built along it); the simple space tests every pair of
 * AABBs, cheap enough below a few hundred geoms; the sphere broad phase
 * (ph_broad.c) needs no space: its geoms belong to none. */
static dSpaceID ph_make_space(ph_space_kind kind)
{
    switch (kind) {
    case PH_SPACE_SPHERES:
        return NULL;
    case PH_SPACE_SAP:
        return dSweepAndPruneSpaceCreate(0, dSAP_AXES_ZXY);
    case PH_SPACE_SIMPLE:
        return dSimpleSpaceCreate(0);
    case PH_SPACE_HASH:
        break;
    }
    return dHashSpaceCreate(0);
}

static void ph_world_setup(ph_world *w)
{
    const ph_profile *p = &w->prof;
    w->world = dWorldCreate();
    /* A threading implementation of its own (ph_guard_internal.h, why). */
    w->threads = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(w->world, dThreadingImplementationGetFunctions(w->threads),
                                         w->threads);
    dWorldSetGravity(w->world, 0, -p->gravity, 0);
    dWorldSetERP(w->world, p->erp);
    dWorldSetCFM(w->world, p->joint_cfm);
    dWorldSetQuickStepNumIterations(w->world, p->iterations);
    dWorldSetContactSurfaceLayer(w->world, p->surface_layer);
    dWorldSetAutoDisableFlag(w->world, 0);
    w->space = ph_make_space((ph_space_kind)p->space);
    w->contacts = dJointGroupCreate(0);
    w->ground = dCreatePlane(w->space, 0, 1, 0, 0);
    w->ode_seed = 0;
}

/* Each part's initial up axis in its own frame (R^T (0, 1, 0)), and its
 * position as built. */
static void ph_upright_ref(ph_world *w)
{
    for (int i = 0; i < w->n_part; i++) {
        double R[9];
        ph_world_part_pose(w, w->part[i].mod, w->part[i].index, w->pos_ref[i], R);
        sh_v3_set(w->up_ref[i], R[3], R[4], R[5]);
    }
}

ph_world *ph_world_create(const rb_model *m, const ph_profile *p, sh_err *err)
{
    ph_world *w = calloc(1, sizeof *w);
    if (!w) {
        sh_err_set(err, m->file, 0, "out of memory building the world (fix: "
                   "free memory or use a smaller robot)");
        return NULL;
    }
    dInitODE2(0);
    ph_guard_install();
    w->model = m;
    w->prof = *p;
    w->fast_since = -1;
    ph_world_setup(w);
    for (int i = 0; i < m->n_mod; i++)
        ph_add_parts(w, i);
    ph_broad_init(w);
    ph_conn_init(w);
    ph_group_init(w);
    if (w->prof.fixed_joints)
        ph_conn_fix_initial(w);
    ph_upright_ref(w);
    return w;
}

void ph_world_destroy(ph_world *w)
{
    if (!w)
        return;
    dJointGroupDestroy(w->contacts);
    if (w->space) {
        dSpaceDestroy(w->space); /* and its geoms */
    } else {
        for (int i = 0; i < w->n_geom; i++)
            dGeomDestroy(w->geom[i]);
        dGeomDestroy(w->ground);
    }
    for (int t = 0; t < MT_COUNT; t++)
        for (int p = 0; p < MT_MAX_PARTS; p++)
            for (int s = 0; s < MT_MAX_SHAPES; s++)
                if (w->tmdata[t][p][s])
                    dGeomTriMeshDataDestroy(w->tmdata[t][p][s]);
    dWorldSetStepThreadingImplementation(w->world, NULL, NULL);
    dWorldDestroy(w->world);
    if (w->ode_error[0])
        ph_guard_quarantine(w->threads);
    else
        dThreadingFreeImplementation(w->threads);
    dCloseODE();
    free(w);
}

static void ph_damp(ph_world *w)
{
    double f = w->prof.linear_damping;
    if (f == 1.0)
        return;
    for (int i = 0; i < w->n_body; i++) {
        const dReal *v = dBodyGetLinearVel(w->body[i]);
        dBodySetLinearVel(w->body[i], v[0] * f, v[1] * f, v[2] * f);
    }
}

static int ph_body_nan(dBodyID b)
{
    const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b),
                *a = dBodyGetAngularVel(b);
    for (int k = 0; k < 3; k++)
        if (!isfinite(p[k]) || !isfinite(v[k]) || !isfinite(a[k]))
            return 1;
    return 0;
}

static int ph_body_fast(const ph_world *w, dBodyID b)
{
    const dReal *v = dBodyGetLinearVel(b), *a = dBodyGetAngularVel(b);
    double vs = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    double as = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    double lim = w->prof.explode_speed;
    return vs > lim * lim || as > 100.0 * lim * lim;
}

/* ODE's exact solver now and then throws one M-TRAN end block into a spin
 * for a step or two (350 rad/s, then back to normal: sim_host/README.md,
 * "Solver glitches"). Only a speed over the limit for PH_EXPLODE_HOLD s is
 * an explosion; a shorter episode is a glitch, counted. */
static void ph_track_speed(ph_world *w)
{
    int fast = 0;
    for (int i = 0; i < w->n_body && !fast; i++)
        fast = ph_body_fast(w, w->body[i]);
    if (fast) {
        if (w->fast_since < 0)
            w->fast_since = w->time;
        w->exploded = w->time - w->fast_since >= PH_EXPLODE_HOLD - 1e-9;
    } else if (w->fast_since >= 0) {
        w->glitches += !w->exploded;
        w->fast_since = -1;
        w->exploded = 0;
    }
}

int ph_world_step(ph_world *w, int n)
{
    if (w->ode_error[0])
        return -1;
    /* ODE's quickstep shuffles constraints with one process-wide RNG; saving
     * it per world keeps each world deterministic even when several run. */
    unsigned long saved = dRandGetSeed();
    dRandSetSeed(w->ode_seed);
    jmp_buf jb;
    if (setjmp(jb)) {
        /* ODE failed inside this step (ph_guard_internal.h): the world is broken. */
        ph_guard_end();
        snprintf(w->ode_error, sizeof w->ode_error, "%s", ph_guard_message());
        dRandSetSeed(saved);
        return -1;
    }
    ph_guard_begin(&jb);
    for (int i = 0; i < n; i++) {
        ph_motor_apply(w);
        ph_conn_update(w);
        if (w->space)
            dSpaceCollide(w->space, w, ph_contact_near);
        else
            ph_broad_collide(w, w, ph_contact_near);
        if (w->prof.exact_solver)
            dWorldStep(w->world, w->prof.dt);
        else
            dWorldQuickStep(w->world, w->prof.dt);
        dJointGroupEmpty(w->contacts);
        ph_damp(w);
        ph_motor_track(w);
        w->time += w->prof.dt;
        ph_track_speed(w);
    }
    ph_guard_end();
    w->ode_seed = dRandGetSeed();
    dRandSetSeed(saved);
    return 0;
}

const char *ph_world_error(const ph_world *w)
{
    return w->ode_error[0] ? w->ode_error : NULL;
}

void ph_world_set_command(ph_world *w, int mod, int joint, ph_mode mode,
                          double value)
{
    w->mod[mod].act[joint] = (ph_act){mode, value};
}

double ph_world_time(const ph_world *w) { return w->time; }
const ph_profile *ph_world_profile(const ph_world *w) { return &w->prof; }
const rb_model *ph_world_model(const ph_world *w) { return w->model; }

/* Fallen: the robot's mass-weighted mean up axis (each part's initial up,
 * turned with the part since the build) tilted more than 60 deg. A reared
 * head, a lifted leg or a curled chain moves it little; a robot on its side
 * or back turns it with the whole robot. */
static int ph_fallen(const ph_world *w)
{
    double u[3] = {0, 0, 0};
    for (int i = 0; i < w->n_part; i++) {
        const ph_part *p = &w->part[i];
        double R[9], pos[3], up[3];
        ph_world_part_pose(w, p->mod, p->index, pos, R);
        sh_m3_mulv(up, R, w->up_ref[i]);
        double m = mt_get(w->model->mod[p->mod].type)->part[p->index].mass;
        for (int k = 0; k < 3; k++)
            u[k] += m * up[k];
    }
    return u[1] < 0.5 * sh_v3_norm(u);
}

/* Mass-weighted mean of the parts' positions now (now) and as built (ref). */
static double ph_centres(const ph_world *w, double now[3], double ref[3])
{
    double mass = 0;
    sh_v3_set(now, 0, 0, 0);
    sh_v3_set(ref, 0, 0, 0);
    for (int i = 0; i < w->n_part; i++) {
        const ph_part *p = &w->part[i];
        double m = mt_get(w->model->mod[p->mod].type)->part[p->index].mass, pos[3], R[9];
        ph_world_part_pose(w, p->mod, p->index, pos, R);
        for (int k = 0; k < 3; k++) {
            now[k] += m * pos[k];
            ref[k] += m * w->pos_ref[i][k];
        }
        mass += m;
    }
    for (int k = 0; k < 3; k++)
        now[k] /= mass, ref[k] /= mass;
    return mass;
}

/* The robot's rotation since the build: the best fit (sh_fit) of the
 * parts' positions, mass-weighted, plus their up axes weighted by
 * PH_UP_WEIGHT m^2. The positions decide wherever they span the robot: a
 * crawler's spinning hemispheres turn their own up axes all the way round
 * (their mean points down 27 % of a 250-iteration run) but hardly move their
 * centres. The up axes decide only the roll of a straight chain, about which
 * positions say nothing. */
#define PH_UP_WEIGHT 1e-4
double ph_world_up_tilt(const ph_world *w)
{
    double c[3], c0[3], S[9] = {0};
    ph_centres(w, c, c0);
    for (int i = 0; i < w->n_part; i++) {
        const ph_part *p = &w->part[i];
        double m = mt_get(w->model->mod[p->mod].type)->part[p->index].mass, pos[3], R[9], up[3];
        ph_world_part_pose(w, p->mod, p->index, pos, R);
        sh_m3_mulv(up, R, w->up_ref[i]);
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 3; k++)
                S[3 * r + k] += m * (w->pos_ref[i][r] - c0[r]) * (pos[k] - c[k]);
        for (int k = 0; k < 3; k++)
            S[3 + k] += PH_UP_WEIGHT * m * up[k]; /* reference up is (0, 1, 0) */
    }
    double Rfit[9], up[3];
    sh_fit_rotation(S, Rfit);
    sh_m3_mulv(up, Rfit, w->model->up);
    return acos(sh_clamp(up[1], -1, 1));
}

int ph_world_glitches(const ph_world *w)
{
    return w->glitches;
}

void ph_world_contact_count(const ph_world *w, long *pairs, long *contacts)
{
    *pairs = w->n_pairs;
    *contacts = w->n_contacts;
}

int ph_world_health(const ph_world *w)
{
    int h = w->ode_error[0] ? PH_HEALTH_ODE_ERROR : 0;
    for (int i = 0; i < w->n_body; i++)
        if (ph_body_nan(w->body[i]))
            h |= PH_HEALTH_NAN;
    if (w->exploded)
        h |= PH_HEALTH_EXPLODED;
    if (ph_fallen(w))
        h |= PH_HEALTH_FALLEN;
    return h;
}
