/* pf_ext: the robot and profile from the resources folder, the world, and
 * the world's part of an FMU state (physics/ph_state.c). */
#include "pf_ext.h"

#include "pf_config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The profile's name: the first line of resources/profile. */
static int read_profile_name(const char *dir, char *name, size_t n, char *msg, size_t len)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/profile", dir);
    FILE *f = fopen(path, "r");
    if (!f || !fgets(name, (int)n, f)) {
        if (f)
            fclose(f);
        snprintf(msg, len, "resources/profile: cannot read the physics profile's name (fix: "
                 "rebuild the FMU with make physics-fmu)");
        return -1;
    }
    fclose(f);
    name[strcspn(name, "\r\n")] = 0;
    return 0;
}

/* The robot must be the one the variable table was compiled for. */
static int check_robot(const rb_model *m, char *msg, size_t len)
{
    if (m->n_mod != PF_N_MOD || strcmp(m->name, PF_ROBOT) != 0) {
        snprintf(msg, len, "resources/robot.yaml is robot %s with %d modules, but this FMU was "
                 "built for %s with %d (fix: rebuild it with make physics-fmu ROBOT=...)",
                 m->name, m->n_mod, PF_ROBOT, PF_N_MOD);
        return -1;
    }
    for (int i = 0; i < m->n_mod; i++)
        if (strcmp(mt_get(m->mod[i].type)->name, PF_TYPE) != 0) {
            snprintf(msg, len, "resources/robot.yaml: module %s is of type %s, not %s (fix: "
                     "rebuild the FMU with make physics-fmu ROBOT=...)", m->mod[i].name,
                     mt_get(m->mod[i].type)->name, PF_TYPE);
            return -1;
        }
    return 0;
}

/* A robot file's text, or NULL (messages name it by its place in the FMU,
 * never by where the FMU was unpacked). */
#define PF_ROBOT_MAX (4 << 20)
static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf = f ? malloc(PF_ROBOT_MAX + 1) : NULL;
    size_t n = buf ? fread(buf, 1, PF_ROBOT_MAX + 1, f) : 0;
    if (f)
        fclose(f);
    if (!buf || n > PF_ROBOT_MAX || memchr(buf, 0, n)) {
        free(buf);
        return NULL;
    }
    buf[n] = 0;
    return buf;
}

static void *create(const char *dir, char *msg, size_t len)
{
    pf_ext *x = calloc(1, sizeof *x);
    char robot[4200], profile[PH_PROFILE_NAME_MAX + 2];
    sh_err err = {0};
    if (!x) {
        snprintf(msg, len, "out of memory");
        return NULL;
    }
    snprintf(robot, sizeof robot, "%s/robot.yaml", dir);
    char *text = read_text(robot);
    if (!text)
        snprintf(msg, len, "resources/robot.yaml: cannot read the robot file (fix: rebuild the FMU "
                 "with make physics-fmu)");
    else if (rb_model_load_text("resources/robot.yaml", text, &x->model, &err))
        snprintf(msg, len, "%s", err.msg);
    else if (check_robot(x->model, msg, len) == 0 &&
             read_profile_name(dir, profile, sizeof profile, msg, len) == 0) {
        x->profile = ph_profile_choose(profile, x->model->mod[0].type, x->model->name,
                                       "profile", "resources/profile", 0, &err);
        if (!x->profile)
            snprintf(msg, len, "%s", err.msg);
        else if (!(x->world = ph_world_create(x->model, x->profile, &err)))
            snprintf(msg, len, "%s", err.msg);
        else {
            free(text);
            return x;
        }
    }
    free(text);
    rb_model_free(x->model);
    free(x);
    return NULL;
}

static void destroy(void *p)
{
    pf_ext *x = p;
    ph_world_destroy(x->world);
    rb_model_free(x->model);
    free(x);
}

static int rebuild(pf_ext *x, char *msg, size_t len)
{
    sh_err err = {0};
    ph_world_destroy(x->world);
    if (!(x->world = ph_world_create(x->model, x->profile, &err))) {
        snprintf(msg, len, "%s", err.msg);
        return -1;
    }
    return 0;
}

static int start(void *p, void *data, double start_time, char *msg, size_t len)
{
    (void)start_time;
    pf_ext *x = p;
    if (rebuild(x, msg, len))
        return -1;
    if (ph_world_step(x->world, (int)lround(x->model->settle / x->profile->dt))) {
        snprintf(msg, len, "physics failure while the robot settled: %s", ph_world_error(x->world));
        return -1;
    }
    return pf_started(data, x, msg, len);
}

static size_t state_size(const void *p)
{
    return ph_world_state_size(((const pf_ext *)p)->world);
}

static void save(const void *p, void *buf)
{
    ph_world_state_save(((const pf_ext *)p)->world, buf);
}

static int check(const void *p, const void *buf, size_t n, char *msg, size_t len)
{
    sh_err err = {0};
    if (ph_world_state_check(((const pf_ext *)p)->world, buf, n, &err) == 0)
        return 0;
    snprintf(msg, len, "%s", err.msg);
    return -1;
}

/* A world broken by an ODE error is rebuilt first: a master may roll back
 * past the failure. */
static int load(void *p, const void *buf, size_t n, char *msg, size_t len)
{
    pf_ext *x = p;
    sh_err err = {0};
    if (ph_world_error(x->world) && rebuild(x, msg, len))
        return -1;
    if (ph_world_state_restore(x->world, buf, n, &err) == 0)
        return 0;
    snprintf(msg, len, "%s", err.msg);
    return -1;
}

const fmu_ext pf_ext_hooks = {create, destroy, start, state_size, save, check, load};
