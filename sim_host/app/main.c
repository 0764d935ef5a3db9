/* sim_host: command-line entry. Modes: the co-simulation (--experiment,
 * app/ap_cosim.h), --replay (a run's controllers from its log), --check
 * (validate robot files), --physics-only (scripted gait, no FMU),
 * --dump-geometry (JSON for the pictures) and --bench-step (microseconds
 * per physics step).  argv[1] picks the mode; ap_cli parses its options. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "app/ap_cli.h"
#include "app/ap_cosim.h"
#include "app/ap_dump.h"
#include "app/ap_resolve.h"
#include "app/ap_run.h"
#include "gait/gt_gait.h"
#include "physics/ph_profile.h"
#include "physics/ph_world.h"
#include "robot/rb_model.h"

#define EXAMPLE_ROBOT "robots/atron-crawler.yaml"

typedef struct {
    int mode;                   /* 'P', 'D' or 'B': ap_opts */
    const char *robot, *gait, *trace;
    const ph_profile *profile;  /* NULL: the robot's default */
    double duration;
    long seed, steps, iterations;
    int settled;
} ap_args;

/* The mass the physics simulates under profile p: M-TRAN parts carry
 * USSR's masses where the profile says so (physics/ph_group.c). */
static double ap_mass_under(const rb_model *m, const ph_profile *p)
{
    double total = 0;
    for (int i = 0; i < m->n_mod; i++) {
        const mt_type *t = mt_get(m->mod[i].type);
        int ussr = m->mod[i].type == MT_MTRAN && p->mtran_masses;
        for (int k = 0; k < t->n_part; k++)
            total += ussr ? t->part[k].ussr_mass : t->part[k].mass;
    }
    return total;
}

/* What --check says of a robot that loads: its size, the profile its runs
 * use unless an experiment names another (the default of its first
 * module's type), and the mass simulated under it. */
static void ap_check_ok(const char *file, const rb_model *m)
{
    const ph_profile *p = ph_profile_default(m->mod[0].type);
    double sim = ap_mass_under(m, p), own = rb_model_mass(m);
    printf("ok: %s: robot '%s', %d modules, %d connections; default profile %s: %.3f kg simulated "
           "(%.3f kg a module)", file, m->name, m->n_mod, m->n_link, p->name, sim, sim / m->n_mod);
    if (sim != own)
        printf(", USSR's masses; %.3f kg with the modules' own (other profiles)", own);
    printf("\n");
}

static int ap_check(int argc, char **argv)
{
    int rc = ap_cli_files(argc, argv, "check", "robot file", EXAMPLE_ROBOT);
    if (rc != AP_CLI_GO)
        return rc;
    int bad = 0;
    for (int i = optind; i < argc; i++) {
        rb_model *m;
        sh_err err;
        if (rb_model_load(argv[i], &m, &err)) {
            fprintf(stderr, "sim_host: error: %s\n", err.msg);
            bad = 1;
            continue;
        }
        ap_check_ok(argv[i], m);
        rb_model_free(m);
    }
    return bad;
}

/* The options of the three physics modes; main picks the mode by argv[1]. */
static const ap_cli_opt ap_opts[] = {
    {"physics-only", 'P', NULL, NULL},
    {"dump-geometry", 'D', "a robot file", EXAMPLE_ROBOT},
    {"bench-step", 'B', "a robot file", EXAMPLE_ROBOT},
    {"robot", 'r', "a robot file", EXAMPLE_ROBOT},
    {"gait", 'g', "a gait file", "robots/gaits/millipede-best.yaml"},
    {"profile", 'p', "a physics profile", "ussr"},
    {"trace", 't', "a CSV file to write", "com.csv"},
    {"duration", 'd', "a non-negative number", "63"},
    {"seed", 's', "an integer in [0, 2147483647]", "1"},
    {"steps", 'n', "an integer in [0, 1000000000]", "3000"},
    {"iterations", 'i', "an integer in [0, 1000000]", "20"},
    {"settled", 'S', NULL, NULL},
    {NULL, 0, NULL, NULL},
};

/* A mode's option: first the mode itself (main found it in argv[1]); the
 * same again is harmless, another one a mistake. */
static int ap_mode(ap_args *a, int id, const char *robot)
{
    if (a->mode && a->mode != id)
        return ap_cli_bad("two modes given (fix: give one of --physics-only, --dump-geometry, "
                          "--bench-step)");
    a->mode = id;
    if (robot)
        a->robot = robot;
    return 0;
}

static int ap_profile(ap_args *a, const char *name)
{
    if (!(a->profile = ph_profile_find(name)))
        return ap_cli_bad("--profile %s: no such profile (fix: use one of %s)", name,
                          ph_profile_names());
    return 0;
}

/* --duration: a finite number >= 0; the counts: whole numbers, 0 for the
 * default (checked here: a huge one must not overflow a long). */
static int ap_number(ap_args *a, int id, const char *v)
{
    switch (id) {
    case 'd': return ap_cli_double(v, &a->duration) || a->duration < 0 ? -1 : 0;
    case 's': return ap_cli_long(v, 0, 2147483647L, &a->seed);
    case 'n': return ap_cli_long(v, 0, 1000000000L, &a->steps);
    default: return ap_cli_long(v, 0, 1000000L, &a->iterations);
    }
}

static int ap_take(void *ctx, int id, const char *v)
{
    ap_args *a = ctx;
    switch (id) {
    case 'P': case 'D': case 'B': return ap_mode(a, id, v);
    case 'r': a->robot = v; return 0;
    case 'g': a->gait = v; return 0;
    case 't': a->trace = v; return 0;
    case 'S': a->settled = 1; return 0;
    case 'p': return ap_profile(a, v);
    default: return ap_number(a, id, v);
    }
}

static int ap_physics_only(const ap_args *a, const rb_model *m,
                           const ph_profile *p)
{
    sh_err err;
    gt_gait *g = gt_gait_load(a->gait, m, &err);
    if (!g) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    FILE *trace = a->trace ? fopen(a->trace, "w") : NULL;
    if (a->trace && !trace) {
        fprintf(stderr, "sim_host: error: cannot write %s (fix: check the folder)\n",
                a->trace);
        gt_gait_free(g);
        return 1;
    }
    ap_run_opts o = {a->duration, (uint64_t)a->seed, trace};
    ap_run_result r;
    int rc = ap_run_physics(m, p, g, &o, &r, &err);
    if (trace)
        fclose(trace);
    if (!rc)
        printf("robot %s gait %s profile %s duration %.2f s\n", m->name,
               g->name, p->name, a->duration);
    gt_gait_free(g);
    if (rc) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    printf("com_velocity_mps %.5f (x %.5f, y %.5f, z %.5f)\n", r.speed,
           r.vel[0], r.vel[1], r.vel[2]);
    printf("steps %ld wall %.3f s realtime_factor %.1f health %d "
           "max_latch_gap_mm %.3f\n", r.steps, r.wall,
           (double)r.steps * p->dt / r.wall, r.health, r.max_latch_gap * 1000);
    printf("touching_pairs_per_step %.2f contacts_per_step %.2f\n",
           r.pairs_per_step, r.contacts_per_step);
    if (r.error[0])
        fprintf(stderr, "sim_host: physics failure: %s\n", r.error);
    return r.health & PH_HEALTH_FAILED ? 3 : 0;
}

static int ap_world_mode(const ap_args *a, const rb_model *m, const ph_profile *p)
{
    sh_err err;
    ph_world *w = ph_world_create(m, p, &err);
    if (!w) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    int settle = (int)(m->settle / p->dt + 0.5), rc = 0;
    if (a->mode == 'D') {
        if (a->settled)
            rc = ph_world_step(w, settle);
        if (!rc && ap_dump_geometry(stdout, w) != 0) {
            fprintf(stderr, "sim_host: error: %s: the geometry could not be written as JSON (a name "
                    "or path that is not UTF-8, or no memory) (fix: use UTF-8 names)\n", m->file);
            ph_world_destroy(w);
            return 1;
        }
    } else {
        long n = a->steps > 0 ? a->steps : 1000;
        rc = ph_world_step(w, settle);
        double t0 = sh_wall_time(), c0 = sh_cpu_time();
        rc = rc ? rc : ph_world_step(w, (int)n);
        double us = (sh_wall_time() - t0) * 1e6 / (double)n;
        double cpu = (sh_cpu_time() - c0) * 1e6 / (double)n;
        if (!rc)
            printf("robot %s modules %d profile %s dt %.4f iterations %d "
                   "us_per_step %.1f cpu_us_per_step %.1f\n", m->name, m->n_mod,
                   p->name, p->dt, p->iterations, us, cpu);
    }
    if (rc)
        fprintf(stderr, "sim_host: physics failure: %s\n", ph_world_error(w));
    ph_world_destroy(w);
    return rc ? 3 : 0;
}

/* The physics modes: AP_CLI_GO, or the exit code. */
static int ap_physics_args(int argc, char **argv, ap_args *a)
{
    int rc = ap_cli_parse(argc, argv, ap_opts, ap_take, a, 0);
    if (rc != AP_CLI_GO || a->mode != 'P')
        return rc;
    const char *missing = !a->robot ? "--robot R.yaml" : !a->gait ? "--gait G.yaml"
                          : a->duration <= 0 ? "--duration S > 0" : NULL;
    if (missing)
        return ap_cli_bad("--physics-only needs %s (fix: add it)", missing);
    return AP_CLI_GO;
}

static int ap_physics(int argc, char **argv)
{
    ap_args a = {0};
    int rc = ap_physics_args(argc, argv, &a);
    if (rc != AP_CLI_GO)
        return rc;
    rb_model *m;
    sh_err err;
    if (rb_model_load(a.robot, &m, &err)) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    const ph_profile *p = ph_profile_choose(a.profile ? a.profile->name : NULL, m->mod[0].type,
                                            m->name, "--profile", a.robot, 0, &err);
    if (!p) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        rb_model_free(m);
        return 1;
    }
    ph_profile tuned;
    if (a.iterations > 0) {
        tuned = *p;
        tuned.iterations = (int)a.iterations;
        p = &tuned;
    }
    rc = a.mode == 'P' ? ap_physics_only(&a, m, p) : ap_world_mode(&a, m, p);
    rb_model_free(m);
    return rc;
}

/* argv[1] "--NAME" or "--NAME=VALUE". */
static int is_mode(const char *arg, const char *name)
{
    size_t n = strlen(name);
    return strncmp(arg, name, n) == 0 && (arg[n] == '\0' || arg[n] == '=');
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        ap_cli_usage(stderr);
        return 2;
    }
    const char *mode = argv[1];
    if (is_mode(mode, "--check"))
        return ap_check(argc, argv);
    if (is_mode(mode, "--replay"))
        return ap_cosim_replay(argc, argv);
    if (is_mode(mode, "--check-fmu"))
        return ap_cosim_check_fmu(argc, argv);
    if (is_mode(mode, "--resolve"))
        return ap_resolve(argc, argv);
    if (is_mode(mode, "--physics-only") || is_mode(mode, "--dump-geometry") ||
        is_mode(mode, "--bench-step"))
        return ap_physics(argc, argv);
    return ap_cosim_run(argc, argv);
}
