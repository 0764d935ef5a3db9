#include "fmu_deps.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct fmu_deps {
    size_t n;
    bool *dep; /* n x n: [unknown][known] */
};

#define MAX_CANDIDATES 8

static bool is_known(const fmu_var *v)
{
    return v->group->causality == FMU_PARAMETER || v->group->causality == FMU_INPUT;
}

/* The candidate values of a known, in a fixed order. */
static int candidates(const fmu_var *v, double *out)
{
    const fmu_var_group *g = v->group;
    double s = fmu_var_start(v), lo = g->min, hi = g->max;
    double mid = g->type == FMU_INTEGER ? floor((lo + hi) / 2) : (lo + hi) / 2;
    double raw[] = {lo, hi, mid, s + 1, s - 1, s + 2, s + 0.5};
    int n_raw = g->type == FMU_REAL ? 7 : 6, n = 0;
    for (int i = 0; i < n_raw; i++) {
        bool dup = raw[i] == s;
        for (int j = 0; j < n && !dup; j++)
            dup = out[j] == raw[i];
        if (!dup && fmu_var_check(v, raw[i]) == 0)
            out[n++] = raw[i];
    }
    return n;
}

static uint64_t lcg(uint64_t *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return *x >> 33;
}

/* Base point b: 0 = the start values; others drawn by the LCG. */
static void base_point(const fmu_model *m, const fmu_var *vars, size_t n, uint64_t *rng, int b,
                       void *data)
{
    fmu_set_start_values(m, data);
    if (b == 0)
        return;
    for (size_t k = 0; k < n; k++) {
        if (!is_known(&vars[k]))
            continue;
        double c[MAX_CANDIDATES];
        int nc = candidates(&vars[k], c);
        uint64_t pick = lcg(rng) % (uint64_t)(nc + 1);
        if (pick > 0)
            fmu_var_put(&vars[k], data, c[pick - 1]);
    }
}

static bool settles(const fmu_model *m, void *data)
{
    char msg[300];
    if (m->check(data, msg, sizeof msg) != 0)
        return false;
    m->setup(data, 0.0);
    return true;
}

static void compare(const fmu_var *vars, size_t n, const void *a, const void *b, size_t known,
                    bool *dep)
{
    for (size_t u = 0; u < n; u++)
        if (vars[u].group->causality == FMU_OUTPUT && fmu_var_get(&vars[u], a) != fmu_var_get(&vars[u], b))
            dep[u * n + known] = true;
}

fmu_deps *fmu_deps_initial(const fmu_model *m)
{
    size_t n = fmu_var_count(m);
    fmu_deps *d = calloc(1, sizeof *d);
    fmu_var *vars = calloc(n, sizeof *vars);
    unsigned char *base = malloc(m->data_size), *ref = malloc(m->data_size),
                  *probe = malloc(m->data_size);
    if (d)
        d->dep = calloc(n * n, sizeof *d->dep);
    if (!d || !d->dep || !vars || !base || !ref || !probe) {
        fmu_deps_free(d);
        d = NULL;
        goto out;
    }
    d->n = n;
    for (uint32_t vr = 0; vr < n; vr++)
        fmu_var_lookup(m, vr, &vars[vr]);
    uint64_t rng = FMU_DEPS_SEED;
    for (int b = 0; b <= FMU_DEPS_BASES; b++) {
        base_point(m, vars, n, &rng, b, base);
        memcpy(ref, base, m->data_size);
        if (!settles(m, ref))
            continue;
        for (size_t k = 0; k < n; k++) {
            if (!is_known(&vars[k]))
                continue;
            double c[MAX_CANDIDATES];
            int nc = candidates(&vars[k], c);
            for (int i = 0; i < nc; i++) {
                memcpy(probe, base, m->data_size);
                if (fmu_var_get(&vars[k], probe) == c[i])
                    continue;
                fmu_var_put(&vars[k], probe, c[i]);
                if (settles(m, probe))
                    compare(vars, n, ref, probe, k, d->dep);
            }
        }
    }
out:
    free(vars);
    free(base);
    free(ref);
    free(probe);
    return d;
}

bool fmu_deps_get(const fmu_deps *d, uint32_t unknown_vr, uint32_t known_vr)
{
    return d->dep[(size_t)unknown_vr * d->n + known_vr];
}

void fmu_deps_free(fmu_deps *d)
{
    if (d)
        free(d->dep);
    free(d);
}
