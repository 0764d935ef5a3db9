/* tp_util: test helpers. */
#include "tp_util.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "common/sh_math.h"

rb_model *tp_load(const char *file)
{
    rb_model *m = NULL;
    sh_err err;
    int rc = rb_model_load(file, &m, &err);
    cr_assert_eq(rc, 0, "loading %s: %s", file, err.msg);
    return m;
}

rb_model *tp_load_text(const char *yaml, sh_err *err, char *path_out, int n)
{
    char path[] = "/tmp/tp_robotXXXXXX";
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(yaml, f);
    fclose(f);
    if (path_out)
        snprintf(path_out, (size_t)n, "%s", path);
    rb_model *m = NULL;
    err->msg[0] = '\0';
    rb_model_load(path, &m, err);
    unlink(path);
    return m;
}

ph_world *tp_world(const rb_model *m, const ph_profile *p)
{
    sh_err err;
    ph_world *w = ph_world_create(m, p, &err);
    cr_assert_not_null(w, "world: %s", err.msg);
    return w;
}

void tp_run(ph_world *w, double seconds)
{
    ph_world_step(w, (int)lround(seconds / ph_world_profile(w)->dt));
}

double tp_conn_gap(const ph_world *w, int mod, int con, int pmod, int pcon)
{
    double a[3], b[3], na[3], nb[3];
    ph_world_conn_world(w, mod, con, a, na);
    ph_world_conn_world(w, pmod, pcon, b, nb);
    return sh_v3_dist(a, b);
}

double tp_conn_misalign(const ph_world *w, int mod, int con, int pmod, int pcon)
{
    double a[3], b[3], na[3], nb[3];
    ph_world_conn_world(w, mod, con, a, na);
    ph_world_conn_world(w, pmod, pcon, b, nb);
    return acos(sh_clamp(-sh_v3_dot(na, nb), -1, 1));
}
