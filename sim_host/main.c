/* sim_host: command-line entry. Modes: the co-simulation (--experiment,
 * cosim/cs_cli.h), --replay (a run's controllers from its log), --check
 * (validate robot files), --physics-only (scripted gait, no FMU),
 * --dump-geometry (JSON for the pictures) and --bench-step (microseconds
 * per physics step). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cosim/cs_cli.h"
#include "gt_gait.h"
#include "ph_profile.h"
#include "ph_world.h"
#include "rb_model.h"
#include "sh_dump.h"
#include "sh_run.h"

typedef struct {
    const char *robot, *gait, *profile, *trace;
    double duration;
    long seed, steps, iterations;
    int settled;
} sh_args;

static int sh_usage(void)
{
    cs_cli_usage();
    fputs("       sim_host --check ROBOT.yaml...\n"
          "       sim_host --physics-only --robot R.yaml --gait G.yaml "
          "--duration S [--profile P] [--seed N] [--trace OUT.csv]\n"
          "       sim_host --dump-geometry R.yaml [--settled] [--profile P]\n"
          "       sim_host --bench-step R.yaml [--steps N] [--profile P]\n"
          "options: --iterations N overrides the profile's quickstep "
          "iterations\n",
          stderr);
    return 2;
}

static int sh_check(int argc, char **argv)
{
    int bad = 0;
    for (int i = 2; i < argc; i++) {
        rb_model *m;
        sh_err err;
        if (rb_model_load(argv[i], &m, &err)) {
            fprintf(stderr, "error: %s\n", err.msg);
            bad = 1;
            continue;
        }
        printf("ok: %s: robot '%s', %d modules, %d connections, %.3f kg\n",
               argv[i], m->name, m->n_mod, m->n_link, rb_model_mass(m));
        rb_model_free(m);
    }
    return argc > 2 ? bad : sh_usage();
}

/* A whole or decimal number option; anything else is an error. */
static int sh_num(const char *k, const char *v, double *out)
{
    char *end;
    *out = strtod(v, &end);
    if (end == v || *end != '\0' || *out < 0) {
        fprintf(stderr, "error: %s '%s' is not a non-negative number (fix: "
                "e.g. %s 10)\n", k, v, k);
        return -1;
    }
    return 0;
}

static int sh_parse_args(int argc, char **argv, int first, sh_args *a)
{
    for (int i = first; i < argc; i++) {
        const char *k = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(k, "--settled") == 0) {
            a->settled = 1;
            continue;
        }
        if (!v) {
            fprintf(stderr, "error: %s needs a value (fix: see usage)\n", k);
            return -1;
        }
        i++;
        double x = 0;
        int num = strcmp(k, "--duration") == 0 || strcmp(k, "--seed") == 0 ||
                  strcmp(k, "--steps") == 0 || strcmp(k, "--iterations") == 0;
        if (num && sh_num(k, v, &x))
            return -1;
        if (strcmp(k, "--robot") == 0) a->robot = v;
        else if (strcmp(k, "--gait") == 0) a->gait = v;
        else if (strcmp(k, "--profile") == 0) a->profile = v;
        else if (strcmp(k, "--trace") == 0) a->trace = v;
        else if (strcmp(k, "--duration") == 0) a->duration = x;
        else if (strcmp(k, "--seed") == 0) a->seed = (long)x;
        else if (strcmp(k, "--steps") == 0) a->steps = (long)x;
        else if (strcmp(k, "--iterations") == 0) a->iterations = (long)x;
        else {
            fprintf(stderr, "error: unknown option %s (fix: see usage)\n", k);
            return -1;
        }
    }
    return 0;
}

static const ph_profile *sh_profile(const sh_args *a, const rb_model *m)
{
    if (!a->profile)
        return ph_profile_default(m->mod[0].type);
    const ph_profile *p = ph_profile_find(a->profile);
    if (!p)
        fprintf(stderr, "error: unknown profile '%s' (fix: use one of %s)\n",
                a->profile, ph_profile_names());
    return p;
}

static int sh_physics_only(const sh_args *a, const rb_model *m,
                           const ph_profile *p)
{
    sh_err err;
    if (!a->gait || a->duration <= 0) {
        fprintf(stderr, "error: --physics-only needs --gait FILE and "
                "--duration S > 0 (fix: add them)\n");
        return 2;
    }
    gt_gait *g = gt_gait_load(a->gait, m, &err);
    if (!g) {
        fprintf(stderr, "error: %s\n", err.msg);
        return 1;
    }
    FILE *trace = a->trace ? fopen(a->trace, "w") : NULL;
    if (a->trace && !trace) {
        fprintf(stderr, "error: cannot write %s (fix: check the folder)\n",
                a->trace);
        gt_gait_free(g);
        return 1;
    }
    sh_run_opts o = {a->duration, (uint64_t)a->seed, trace};
    sh_run_result r;
    int rc = sh_run_physics(m, p, g, &o, &r, &err);
    if (trace)
        fclose(trace);
    if (!rc)
        printf("robot %s gait %s profile %s duration %.2f s\n", m->name,
               g->name, p->name, a->duration);
    gt_gait_free(g);
    if (rc) {
        fprintf(stderr, "error: %s\n", err.msg);
        return 1;
    }
    printf("com_velocity_mps %.5f (x %.5f, y %.5f, z %.5f)\n", r.speed,
           r.vel[0], r.vel[1], r.vel[2]);
    printf("steps %ld wall %.3f s realtime_factor %.1f health %d "
           "max_latch_gap_mm %.3f\n", r.steps, r.wall,
           (double)r.steps * p->dt / r.wall, r.health, r.max_latch_gap * 1000);
    if (r.error[0])
        fprintf(stderr, "sim_host: physics failure: %s\n", r.error);
    return r.health & PH_HEALTH_FAILED ? 3 : 0;
}

static int sh_world_mode(const char *mode, const sh_args *a, const rb_model *m,
                         const ph_profile *p)
{
    sh_err err;
    ph_world *w = ph_world_create(m, p, &err);
    if (!w) {
        fprintf(stderr, "error: %s\n", err.msg);
        return 1;
    }
    int settle = (int)(m->settle / p->dt + 0.5), rc = 0;
    if (strcmp(mode, "--dump-geometry") == 0) {
        if (a->settled)
            rc = ph_world_step(w, settle);
        if (!rc)
            sh_dump_geometry(stdout, w);
    } else {
        long n = a->steps > 0 ? a->steps : 1000;
        rc = ph_world_step(w, settle);
        double t0 = sh_wall_time();
        rc = rc ? rc : ph_world_step(w, (int)n);
        double us = (sh_wall_time() - t0) * 1e6 / (double)n;
        if (!rc)
            printf("robot %s modules %d profile %s dt %.4f iterations %d "
                   "us_per_step %.1f\n", m->name, m->n_mod, p->name, p->dt,
                   p->iterations, us);
    }
    if (rc)
        fprintf(stderr, "sim_host: physics failure: %s\n", ph_world_error(w));
    ph_world_destroy(w);
    return rc ? 3 : 0;
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return sh_usage();
    const char *mode = argv[1];
    if (strcmp(mode, "--check") == 0)
        return sh_check(argc, argv);
    if (strcmp(mode, "--replay") == 0)
        return cs_cli_replay(argc, argv);
    if (strcmp(mode, "--check-fmu") == 0)
        return cs_cli_check_fmu(argc, argv);
    if (strcmp(mode, "--help") == 0) {
        sh_usage();
        return 0;
    }
    if (strcmp(mode, "--physics-only") && strcmp(mode, "--dump-geometry") &&
        strcmp(mode, "--bench-step"))
        return cs_cli_run(argc, argv);
    sh_args a = {0};
    int world_mode = strcmp(mode, "--dump-geometry") == 0 ||
                     strcmp(mode, "--bench-step") == 0;
    if (world_mode && argc > 2)
        a.robot = argv[2];
    else if (strcmp(mode, "--physics-only") != 0)
        return sh_usage();
    if (sh_parse_args(argc, argv, world_mode ? 3 : 2, &a))
        return 2;
    if (!a.robot)
        return sh_usage();
    rb_model *m;
    sh_err err;
    if (rb_model_load(a.robot, &m, &err)) {
        fprintf(stderr, "error: %s\n", err.msg);
        return 1;
    }
    const ph_profile *p = sh_profile(&a, m);
    ph_profile tuned;
    if (p && a.iterations > 0) {
        tuned = *p;
        tuned.iterations = (int)a.iterations;
        p = &tuned;
    }
    int rc = !p ? 2 : world_mode ? sh_world_mode(mode, &a, m, p)
                                 : sh_physics_only(&a, m, p);
    rb_model_free(m);
    return rc;
}
