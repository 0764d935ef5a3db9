/* The shared loader of fmu_harness.h. */
#include "fmu_harness.h"

#include <criterion/criterion.h>
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FH_NAME(name) #name,
const char *const fh_function_names[] = {FH_FUNCTIONS(FH_NAME)};
#undef FH_NAME
const size_t fh_n_functions = sizeof fh_function_names / sizeof fh_function_names[0];

char fh_last_log[1024];

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env, (void)name, (void)status, (void)category;
    va_list ap;
    va_start(ap, message);
    vsnprintf(fh_last_log, sizeof fh_last_log, message, ap);
    va_end(ap);
}

const fmi2CallbackFunctions fh_callbacks = {logger, calloc, free, NULL, NULL};

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    cr_assert(f, "cannot open %s (run make fmus)", path);
    cr_assert_eq(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    cr_assert_geq(n, 0);
    rewind(f);
    char *text = malloc((size_t)n + 1);
    cr_assert(text);
    cr_assert_eq(fread(text, 1, (size_t)n, f), (size_t)n, "reading %s", path);
    fclose(f);
    text[n] = 0;
    return text;
}

/* dlsym's object pointer to a function pointer through memcpy (ISO C). */
static void symbol(void *so, const char *id, const char *name, void *fn, size_t size)
{
    void *p = dlsym(so, name);
    cr_assert(p, "%s lacks %s", id, name);
    memcpy(fn, &p, size);
}

void fh_load(fh_fmu *f, const char *id)
{
    char path[512];
    memset(f, 0, sizeof *f);
    snprintf(path, sizeof path, BUILD_DIR "/stage/%s/binaries/linux64/%s.so", id, id);
    f->so = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    cr_assert(f->so, "dlopen %s: %s", path, dlerror());
#define FH_SYMBOL(name) symbol(f->so, id, #name, &f->name, sizeof f->name);
    FH_FUNCTIONS(FH_SYMBOL)
#undef FH_SYMBOL
    snprintf(path, sizeof path, BUILD_DIR "/stage/%s/modelDescription.xml", id);
    f->xml = read_file(path);
    const char *g = strstr(f->xml, "guid=\"");
    cr_assert(g, "%s has no guid", path);
    g += 6;
    const char *end = strchr(g, '"');
    cr_assert(end && (size_t)(end - g) < sizeof f->guid, "%s: a guid of the wrong form", path);
    memcpy(f->guid, g, (size_t)(end - g));
}

void fh_unload(fh_fmu *f)
{
    free(f->xml);
    if (f->so)
        dlclose(f->so);
    memset(f, 0, sizeof *f);
}

int fh_find_vr(const fh_fmu *f, const char *name, fmi2ValueReference *vr)
{
    char pat[128];
    snprintf(pat, sizeof pat, "<ScalarVariable name=\"%s\" valueReference=\"", name);
    const char *p = strstr(f->xml, pat);
    if (!p)
        return 0;
    *vr = (fmi2ValueReference)strtoul(p + strlen(pat), NULL, 10);
    return 1;
}

fmi2ValueReference fh_vr(const fh_fmu *f, const char *name)
{
    fmi2ValueReference vr = 0;
    cr_assert(fh_find_vr(f, name, &vr), "modelDescription.xml has no variable %s", name);
    return vr;
}

unsigned fh_variable_count(const fh_fmu *f)
{
    unsigned n = 0;
    for (const char *p = f->xml; (p = strstr(p, "<ScalarVariable ")); p++)
        n++;
    return n;
}
