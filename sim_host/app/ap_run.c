/* ap_run: physics-only runner shared by the CLI, the tests and the bench. */
#include "app/ap_run.h"

#include <math.h>
#include <time.h>

#include "physics/ph_world.h"

double sh_wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double sh_cpu_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void ap_run_trace(FILE *f, const ph_world *w, double t)
{
    double c[3];
    ph_world_com(w, c);
    fprintf(f, "%.3f,%.9g,%.9g,%.9g\n", t, c[0], c[1], c[2]);
}

int ap_run_physics(const rb_model *m, const ph_profile *p, const gt_gait *g,
                   const ap_run_opts *o, ap_run_result *res, sh_err *err)
{
    double start = sh_wall_time();
    res->health = 0;
    res->max_latch_gap = 0;
    res->error[0] = 0;
    ph_world *w = ph_world_create(m, p, err);
    if (!w)
        return -1;
    int settle = (int)lround(m->settle / p->dt);
    long n = lround(o->duration / p->dt), i = 0;
    /* A broken world (an ODE error) ends the run early: health says so. */
    if (ph_world_step(w, settle))
        n = 0;
    ph_world_com(w, res->com0);
    long pairs0, contacts0;
    ph_world_contact_count(w, &pairs0, &contacts0);
    int trace_every = (int)lround(0.1 / p->dt);
    gt_run run;
    gt_run_init(&run, g, o->seed);
    if (o->trace)
        fprintf(o->trace, "t,com_x,com_y,com_z\n");
    for (; i < n; i++) {
        double t = (double)i * p->dt;
        if (i % trace_every == 0) {
            if (o->trace)
                ap_run_trace(o->trace, w, t);
            res->health |= ph_world_health(w) & PH_HEALTH_FAILED;
            double gap = ph_world_max_latch_gap(w);
            res->max_latch_gap = gap > res->max_latch_gap ? gap : res->max_latch_gap;
        }
        gt_apply(g, &run, w, t);
        if (ph_world_step(w, 1))
            break;
    }
    ph_world_com(w, res->com1);
    long pairs1, contacts1;
    ph_world_contact_count(w, &pairs1, &contacts1);
    res->pairs_per_step = i ? (double)(pairs1 - pairs0) / (double)i : 0;
    res->contacts_per_step = i ? (double)(contacts1 - contacts0) / (double)i : 0;
    for (int k = 0; k < 3; k++)
        res->vel[k] = o->duration > 0 ? (res->com1[k] - res->com0[k]) / o->duration : 0;
    res->speed = hypot(res->vel[0], res->vel[2]);
    res->steps = settle + i;
    res->health |= ph_world_health(w);
    if (ph_world_error(w))
        snprintf(res->error, sizeof res->error, "%s", ph_world_error(w));
    ph_world_destroy(w);
    res->wall = sh_wall_time() - start;
    return 0;
}
