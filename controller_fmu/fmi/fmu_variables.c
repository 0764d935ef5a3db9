#include "fmu_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

size_t fmu_group_count(const fmu_var_group *g)
{
    size_t n = 1;
    for (int d = 0; d < 3 && g->dim[d]; d++)
        n *= g->dim[d];
    return n;
}

size_t fmu_var_count(const fmu_model *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->n_groups; i++)
        n += fmu_group_count(&m->groups[i]);
    return n;
}

static size_t element_size(fmu_type t)
{
    return t == FMU_REAL ? sizeof(double) : sizeof(int32_t);
}

int fmu_var_lookup(const fmu_model *m, uint32_t vr, fmu_var *v)
{
    size_t k = vr;
    for (size_t i = 0; i < m->n_groups; i++) {
        const fmu_var_group *g = &m->groups[i];
        size_t n = fmu_group_count(g);
        if (k >= n) {
            k -= n;
            continue;
        }
        v->group = g;
        v->offset = g->offset + k * element_size(g->type);
        /* Row-major: the last dimension varies fastest. */
        size_t rest = k;
        for (int d = 2; d >= 0; d--) {
            uint32_t extent = g->dim[d] ? g->dim[d] : 1;
            v->index[d] = (uint32_t)(rest % extent);
            rest /= extent;
        }
        return 0;
    }
    return -1;
}

void fmu_var_name(const fmu_var *v, char *buf, size_t len)
{
    const fmu_var_group *g = v->group;
    int n = snprintf(buf, len, "%s", g->name);
    for (int d = 0; d < 3 && g->dim[d] && n > 0 && (size_t)n < len; d++)
        n += snprintf(buf + n, len - (size_t)n, "%s%u", d == 0 ? "[" : ",",
                      (unsigned)v->index[d] + 1);
    if (g->dim[0] && n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, "]");
}

double fmu_var_start(const fmu_var *v)
{
    const fmu_var_group *g = v->group;
    if (!g->starts)
        return g->start;
    return g->starts[(v->offset - g->offset) / element_size(g->type)];
}

double fmu_var_get(const fmu_var *v, const void *data)
{
    const char *p = (const char *)data + v->offset;
    if (v->group->type == FMU_REAL) {
        double x;
        memcpy(&x, p, sizeof x);
        return x;
    }
    int32_t k;
    memcpy(&k, p, sizeof k);
    return (double)k;
}

void fmu_var_put(const fmu_var *v, void *data, double x)
{
    char *p = (char *)data + v->offset;
    if (v->group->type == FMU_REAL)
        memcpy(p, &x, sizeof x);
    else {
        int32_t k = (int32_t)x;
        memcpy(p, &k, sizeof k);
    }
}

void fmu_set_start_values(const fmu_model *m, void *data)
{
    size_t n = fmu_var_count(m);
    memset(data, 0, m->data_size);
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        fmu_var_lookup(m, vr, &v);
        if (v.group->causality == FMU_PARAMETER || v.group->causality == FMU_INPUT)
            fmu_var_put(&v, data, fmu_var_start(&v));
    }
}

int fmu_var_check(const fmu_var *v, double x)
{
    const fmu_var_group *g = v->group;
    /* NaN fails every comparison, so it is refused here too. */
    if (!(x >= g->min && x <= g->max) || !isfinite(x))
        return -1;
    if (g->type == FMU_INTEGER && x != floor(x))
        return -1;
    return 0;
}

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

void fmu_guid(const fmu_model *m, char *buf)
{
    uint64_t h1 = 0xcbf29ce484222325ULL, h2 = 0x84222325cbf29ce4ULL;
    h1 = fnv1a(h1, m->identifier, strlen(m->identifier));
    size_t n = fmu_var_count(m);
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        char name[96];
        fmu_var_lookup(m, vr, &v);
        fmu_var_name(&v, name, sizeof name);
        int kind[2] = {(int)v.group->type, (int)v.group->causality};
        h1 = fnv1a(h1, name, strlen(name));
        h1 = fnv1a(h1, kind, sizeof kind);
        h2 = fnv1a(h2, &h1, sizeof h1);
    }
    h2 = fnv1a(h2, &m->data_size, sizeof m->data_size);
    snprintf(buf, 39, "{%08x-%04x-%04x-%04x-%012llx}", (unsigned)(h1 >> 32),
             (unsigned)(h1 >> 16) & 0xffffu, (unsigned)h1 & 0xffffu,
             (unsigned)(h2 >> 48), (unsigned long long)(h2 & 0xffffffffffffULL));
}
