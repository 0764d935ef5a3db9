/* The shared, strict FMI 2.0 Co-Simulation layer of every controller FMU.
 *
 * It owns everything FMI: the state machine, argument and GUID checks,
 * logging categories, copied callbacks, value references, range checks
 * and FMU state.  A model (fmu_model.h) supplies only a variable table and
 * three functions.  Every call that breaks the rules returns fmi2Error with
 * a logged message naming the function, the variable and what is allowed,
 * and leaves the instance in the Error state (spec section 4.2.4), from
 * which fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance recover. */
#include "fmi2Functions.h"
#include "fmu_model.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define M (&fmu_the_model)

typedef enum {
    S_INSTANTIATED = 1 << 0,
    S_INIT = 1 << 1,
    S_STEP_COMPLETE = 1 << 2,
    S_STEP_FAILED = 1 << 3,
    S_TERMINATED = 1 << 4,
    S_ERROR = 1 << 5,
    S_FATAL = 1 << 6
} fsm_state;

#define S_ANY_LIVE (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED | S_ERROR)
#define S_READABLE (S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED | S_ERROR)

enum { CAT_EVENTS, CAT_WARNING, CAT_DISCARD, CAT_ERROR, CAT_FATAL, CAT_ALL, N_CATS };
static const char *const category_names[N_CATS] = {
    "logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"};

/* The two callbacks used, copied: the caller's struct is only valid during
 * fmi2Instantiate (and has const members in the FMI 2.0.0 headers, so it
 * cannot be assigned as a whole). */
typedef struct {
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment componentEnvironment;
} callbacks;

typedef struct {
    callbacks cb;
    char *name;
    fsm_state state;
    bool log_on[N_CATS];
    bool dirty;               /* parameters changed since the last setup */
    double time, start_time, stop_time;
    bool stop_defined;
    void *data;
    void *ext;                /* the part outside the data (fmu_ext), or NULL */
    fmu_var *vars;            /* every variable by value reference, looked up once */
    char guid[40];            /* computed once: it hashes every variable name */
    size_t n_vars;
} instance;

/* A serialised FMU state: this header, then the model data, then ext_size
 * bytes of the part outside it (fmu_ext; none for the controllers).
 * Native byte order and no pointers, so it restores in a fresh process on
 * this platform; the GUID guards against restoring into another model. */
#define STATE_MAGIC 0x474c4653u /* "GLFS" */
typedef struct {
    uint32_t magic;
    uint32_t data_size;
    char guid[40];
    int32_t state;
    int32_t dirty;
    double time, start_time, stop_time;
    int32_t stop_defined;
    uint32_t ext_size;
} state_header;

/* ---- logging ------------------------------------------------------------ */

static void log_msg(const instance *in, fmi2Status status, int cat, const char *fmt, ...)
{
    if (!in->cb.logger || !(in->log_on[cat] || in->log_on[CAT_ALL]))
        return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    /* "%s" so that a '#' or '%' in the text is never read as a format. */
    in->cb.logger(in->cb.componentEnvironment, in->name, status, category_names[cat], "%s", buf);
}

#define LOG_ERROR(in, ...) log_msg((in), fmi2Error, CAT_ERROR, __VA_ARGS__)
#define LOG_EVENT(in, ...) log_msg((in), fmi2OK, CAT_EVENTS, __VA_ARGS__)

static fmi2Status fail(instance *in, const char *fn, const char *fmt, ...)
{
    char buf[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    LOG_ERROR(in, "%s: %s", fn, buf);
    in->state = S_ERROR;
    return fmi2Error;
}

static const char *state_name(fsm_state s)
{
    switch (s) {
    case S_INSTANTIATED: return "Instantiated";
    case S_INIT: return "InitializationMode";
    case S_STEP_COMPLETE: return "StepComplete";
    case S_STEP_FAILED: return "StepFailed";
    case S_TERMINATED: return "Terminated";
    case S_ERROR: return "Error";
    default: return "Fatal";
    }
}

/* Rejects a NULL instance and calls not allowed in the current state. */
static bool allowed(instance *in, const char *fn, unsigned states)
{
    if (!in)
        return false;
    if (in->state & states)
        return true;
    if (in->state != S_FATAL)
        fail(in, fn, "illegal call sequence: not allowed in state %s", state_name(in->state));
    return false;
}

#define CHECK(fn, states)                     \
    instance *in = (instance *)c;             \
    if (!allowed(in, fn, (states)))           \
        return fmi2Error

static bool null_arg(instance *in, const char *fn, const void *p, const char *arg, size_t n)
{
    if (p || n == 0)
        return false;
    fail(in, fn, "argument %s is NULL", arg);
    return true;
}

/* ---- common functions --------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n,
                               const fmi2String categories[])
{
    CHECK("fmi2SetDebugLogging", S_ANY_LIVE);
    if (n == 0) {
        for (int k = 0; k < N_CATS; k++)
            in->log_on[k] = loggingOn;
        return fmi2OK;
    }
    if (null_arg(in, "fmi2SetDebugLogging", categories, "categories", n))
        return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        int k = 0;
        while (k < N_CATS && (!categories[i] || strcmp(categories[i], category_names[k]) != 0))
            k++;
        if (k == N_CATS)
            return fail(in, "fmi2SetDebugLogging",
                        "unknown log category \"%s\"; allowed: logEvents, logStatusWarning, "
                        "logStatusDiscard, logStatusError, logStatusFatal, logAll",
                        categories[i] ? categories[i] : "(null)");
        in->log_on[k] = loggingOn;
    }
    return fmi2OK;
}

static void report(const fmi2CallbackFunctions *cb, fmi2String name, const char *msg,
                   const char *arg);

/* The model reaches the part outside its data through this pointer. */
static void put_ext(void *data, void *ext)
{
    if (M->ext)
        memcpy((char *)data + M->ext_offset, &ext, sizeof ext);
}

static void set_start_values(instance *in)
{
    fmu_set_start_values(M, in->data);
    put_ext(in->data, in->ext);
    in->dirty = true;
}

/* fmi2Instantiate's resourceLocation as a path: a file URI ("file:///a/b"
 * or "file:/a/b", %XX escapes decoded).  Returns false if it is none. */
static bool resource_path(const char *uri, char *out, size_t len)
{
    if (!uri || strncmp(uri, "file:", 5) != 0)
        return false;
    const char *p = uri + 5;
    if (strncmp(p, "///", 3) == 0)
        p += 2;
    else if (strncmp(p, "//localhost/", 12) == 0)
        p += 11;
    if (*p != '/')
        return false;
    size_t n = 0;
    for (; *p; p++) {
        int c = (unsigned char)*p;
        if (c == '%') {
            unsigned v;
            if (!p[1] || !p[2] || sscanf(p + 1, "%2x", &v) != 1 || v == 0)
                return false;
            c = (int)v;
            p += 2;
        }
        if (n + 1 >= len)
            return false;
        out[n++] = (char)c;
    }
    out[n] = 0;
    return true;
}

/* The part outside the data, made from the resources folder. */
static void *make_ext(const fmi2CallbackFunctions *cb, fmi2String name, const char *uri)
{
    char path[4096], msg[600] = "";
    if (!resource_path(uri, path, sizeof path)) {
        report(cb, name, "resourceLocation must be a file URI of the FMU's resources folder; got ",
               uri ? uri : "NULL");
        return NULL;
    }
    void *ext = M->ext->create(path, msg, sizeof msg);
    if (!ext)
        report(cb, name, msg, NULL);
    return ext;
}

static void report(const fmi2CallbackFunctions *cb, fmi2String name, const char *msg,
                   const char *arg)
{
    if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, name ? name : "?", fmi2Error, "logStatusError",
                   "fmi2Instantiate: %s%s", msg, arg ? arg : "");
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resourceLocation, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)visible;
    char own_guid[40];
    fmu_guid(M, own_guid);
    if (!cb || !cb->logger)
        return NULL; /* nobody to tell, and the spec requires a logger */
    if (!name || !*name) {
        report(cb, name, "instanceName must be a non-empty string", NULL);
        return NULL;
    }
    if (M->instantiating)
        M->instantiating(name);
    if (type != fmi2CoSimulation) {
        report(cb, name, "this FMU supports only fmi2CoSimulation", NULL);
        return NULL;
    }
    if (!guid || strcmp(guid, own_guid) != 0) {
        report(cb, name, "GUID mismatch: the modelDescription.xml does not belong to this binary; "
               "expected ", own_guid);
        return NULL;
    }
    void *ext = M->ext ? make_ext(cb, name, resourceLocation) : NULL;
    if (M->ext && !ext)
        return NULL;
    size_t n_vars = fmu_var_count(M);
    instance *in = calloc(1, sizeof *in);
    char *nm = malloc(strlen(name) + 1);
    void *data = calloc(1, M->data_size);
    fmu_var *vars = calloc(n_vars, sizeof *vars);
    if (!in || !nm || !data || !vars) {
        free(in);
        free(nm);
        free(data);
        free(vars);
        if (ext)
            M->ext->destroy(ext);
        report(cb, name, "out of memory", NULL);
        return NULL;
    }
    for (uint32_t vr = 0; vr < n_vars; vr++)
        fmu_var_lookup(M, vr, &vars[vr]);
    in->vars = vars;
    in->n_vars = n_vars;
    memcpy(in->guid, own_guid, sizeof in->guid);
    strcpy(nm, name);
    in->cb.logger = cb->logger;
    in->cb.componentEnvironment = cb->componentEnvironment;
    in->name = nm;
    in->data = data;
    in->ext = ext;
    in->state = S_INSTANTIATED;
    for (int k = 0; k < N_CATS; k++)
        in->log_on[k] = loggingOn;
    /* Errors are always reported, as in the Reference-FMUs: a bad parameter
     * must never fail silently. */
    in->log_on[CAT_DISCARD] = in->log_on[CAT_ERROR] = in->log_on[CAT_FATAL] = true;
    set_start_values(in);
    return in;
}

void fmi2FreeInstance(fmi2Component c)
{
    instance *in = (instance *)c;
    if (!in)
        return;
    if (in->ext)
        M->ext->destroy(in->ext);
    free(in->data);
    free(in->name);
    free(in->vars);
    free(in);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    CHECK("fmi2SetupExperiment", S_INSTANTIATED);
    (void)toleranceDefined;
    (void)tolerance;
    if (!isfinite(startTime))
        return fail(in, "fmi2SetupExperiment", "startTime must be finite");
    if (stopTimeDefined && !(stopTime >= startTime))
        return fail(in, "fmi2SetupExperiment", "stopTime %g is before startTime %g", stopTime, startTime);
    in->start_time = in->time = startTime;
    in->stop_defined = stopTimeDefined;
    in->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    CHECK("fmi2EnterInitializationMode", S_INSTANTIATED);
    in->state = S_INIT;
    return fmi2OK;
}

/* Checks parameters and (re)computes the initial state when they changed. */
static fmi2Status settle(instance *in, const char *fn)
{
    if (!in->dirty)
        return fmi2OK;
    char msg[300] = "";
    if (M->check(in->data, msg, sizeof msg) != 0)
        return fail(in, fn, "%s", msg);
    M->setup(in->data, in->start_time);
    if (M->ext && M->ext->start(in->ext, in->data, in->start_time, msg, sizeof msg) != 0)
        return fail(in, fn, "%s", msg);
    in->dirty = false;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    CHECK("fmi2ExitInitializationMode", S_INIT);
    if (settle(in, "fmi2ExitInitializationMode") != fmi2OK)
        return fmi2Error;
    in->state = S_STEP_COMPLETE;
    LOG_EVENT(in, "initialised at t = %g", in->start_time);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    CHECK("fmi2Terminate", S_STEP_COMPLETE | S_STEP_FAILED);
    in->state = S_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    CHECK("fmi2Reset", S_ANY_LIVE);
    set_start_values(in);
    in->time = in->start_time = 0;
    in->stop_defined = false;
    in->state = S_INSTANTIATED;
    return fmi2OK;
}

/* ---- get and set -------------------------------------------------------- */

static const char *causality_name(fmu_causality k)
{
    static const char *const names[] = {"parameter", "input", "output", "local"};
    return names[k];
}

static bool lookup(instance *in, const char *fn, fmi2ValueReference vr, fmu_type type, fmu_var *v)
{
    if (vr >= in->n_vars) {
        fail(in, fn, "unknown value reference %u (this FMU has 0..%u)", (unsigned)vr,
             (unsigned)in->n_vars - 1);
        return false;
    }
    *v = in->vars[vr];
    if (v->group->type != type) {
        char name[96];
        fmu_var_name(v, name, sizeof name);
        fail(in, fn, "variable %s (vr %u) is not of this type", name, (unsigned)vr);
        return false;
    }
    return true;
}

static bool settable(instance *in, const char *fn, const fmu_var *v)
{
    fmu_causality k = v->group->causality;
    bool output = k == FMU_OUTPUT || k == FMU_LOCAL;
    bool fixed = k == FMU_PARAMETER && !(in->state & (S_INSTANTIATED | S_INIT));
    if (!output && !fixed)
        return true;
    char name[96];
    fmu_var_name(v, name, sizeof name);
    if (output)
        fail(in, fn, "variable %s is an %s and cannot be set", name, causality_name(k));
    else
        fail(in, fn, "parameter %s is fixed after initialisation", name);
    return false;
}

/* The shortest text that reads back as x, so messages show 1e-06, not
 * 9.9999999999999995e-07. */
static void shortest(double x, char *buf, size_t len)
{
    for (int digits = 6; digits <= 17; digits++) {
        snprintf(buf, len, "%.*g", digits, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

static void print_range(const fmu_var_group *g, char *buf, size_t len)
{
    char lo[32], hi[32];
    shortest(g->min, lo, sizeof lo);
    shortest(g->max, hi, sizeof hi);
    snprintf(buf, len, "%s in [%s, %s]", g->type == FMU_INTEGER ? "whole numbers" : "finite numbers",
             lo, hi);
}

static bool in_range(instance *in, const char *fn, const fmu_var *v, double x)
{
    if (fmu_var_check(v, x) == 0)
        return true;
    char name[96], range[96], value[32];
    fmu_var_name(v, name, sizeof name);
    print_range(v->group, range, sizeof range);
    shortest(x, value, sizeof value);
    if (!isfinite(x))
        fail(in, fn, "%s = %s is not a finite number", name, value);
    else
        fail(in, fn, "%s = %s is out of range; allowed: %s", name, value, range);
    return false;
}

static fmi2Status get_values(fmi2Component c, const char *fn, const fmi2ValueReference vr[],
                             size_t n, fmu_type type, void *out)
{
    CHECK(fn, S_READABLE);
    if (null_arg(in, fn, vr, "vr", n) || null_arg(in, fn, out, "value", n))
        return fmi2Error;
    if (in->state == S_INIT && settle(in, fn) != fmi2OK)
        return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        fmu_var v;
        if (!lookup(in, fn, vr[i], type, &v))
            return fmi2Error;
        const char *p = (const char *)in->data + v.offset;
        if (type == FMU_REAL)
            memcpy((fmi2Real *)out + i, p, sizeof(double));
        else {
            int32_t x;
            memcpy(&x, p, sizeof x);
            ((fmi2Integer *)out)[i] = x;
        }
    }
    return fmi2OK;
}

static fmi2Status set_values(fmi2Component c, const char *fn, const fmi2ValueReference vr[],
                             size_t n, fmu_type type, const void *values)
{
    CHECK(fn, S_INSTANTIATED | S_INIT | S_STEP_COMPLETE);
    if (null_arg(in, fn, vr, "vr", n) || null_arg(in, fn, values, "value", n))
        return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        fmu_var v;
        if (!lookup(in, fn, vr[i], type, &v) || !settable(in, fn, &v))
            return fmi2Error;
        double x = type == FMU_REAL ? ((const fmi2Real *)values)[i]
                                    : (double)((const fmi2Integer *)values)[i];
        if (!in_range(in, fn, &v, x))
            return fmi2Error;
        char *p = (char *)in->data + v.offset;
        if (type == FMU_REAL)
            memcpy(p, &x, sizeof x);
        else {
            int32_t k = ((const fmi2Integer *)values)[i];
            memcpy(p, &k, sizeof k);
        }
        /* Before initialisation ends, inputs count like parameters: the
         * initial outputs are computed from both (InitialUnknowns). */
        if (v.group->causality == FMU_PARAMETER || (in->state & (S_INSTANTIATED | S_INIT)))
            in->dirty = true;
    }
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[])
{
    return get_values(c, "fmi2GetReal", vr, n, FMU_REAL, value);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[])
{
    return get_values(c, "fmi2GetInteger", vr, n, FMU_INTEGER, value);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[])
{
    return set_values(c, "fmi2SetReal", vr, n, FMU_REAL, value);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer value[])
{
    return set_values(c, "fmi2SetInteger", vr, n, FMU_INTEGER, value);
}

/* The controllers have no Boolean or String variables. */
static fmi2Status no_such_type(fmi2Component c, const char *fn, size_t n, unsigned states)
{
    CHECK(fn, states);
    if (n == 0)
        return fmi2OK;
    return fail(in, fn, "this FMU has no variables of this type");
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2GetBoolean", n, S_READABLE);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2GetString", n, S_READABLE);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2SetBoolean", n, S_INSTANTIATED | S_INIT | S_STEP_COMPLETE);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2SetString", n, S_INSTANTIATED | S_INIT | S_STEP_COMPLETE);
}

/* ---- FMU state ---------------------------------------------------------- */

static size_t ext_size(const instance *in)
{
    return M->ext ? M->ext->state_size(in->ext) : 0;
}

static size_t state_size(const instance *in)
{
    return sizeof(state_header) + M->data_size + ext_size(in);
}

static void write_state(const instance *in, unsigned char *buf)
{
    state_header h = {0};
    h.magic = STATE_MAGIC;
    h.data_size = (uint32_t)M->data_size;
    memcpy(h.guid, in->guid, sizeof h.guid);
    h.state = (int32_t)in->state;
    h.dirty = in->dirty;
    h.time = in->time;
    h.start_time = in->start_time;
    h.stop_time = in->stop_time;
    h.stop_defined = in->stop_defined;
    h.ext_size = (uint32_t)ext_size(in);
    memcpy(buf, &h, sizeof h);
    memcpy(buf + sizeof h, in->data, M->data_size);
    put_ext(buf + sizeof h, NULL);
    if (M->ext)
        M->ext->save(in->ext, buf + sizeof h + M->data_size);
}

/* Every variable of the table in its declared range. */
static bool variables_in_range(const instance *in, const void *data, char *why, size_t len)
{
    for (uint32_t vr = 0; vr < in->n_vars; vr++) {
        fmu_var v = in->vars[vr];
        double x = fmu_var_get(&v, data);
        if (fmu_var_check(&v, x) != 0) {
            char name[96], range[96], value[32];
            fmu_var_name(&v, name, sizeof name);
            print_range(v.group, range, sizeof range);
            shortest(x, value, sizeof value);
            snprintf(why, len, "state holds %s = %s; allowed: %s", name, value, range);
            return false;
        }
    }
    return true;
}

/* Checks a state blob before anything is changed: the header, every
 * variable against its range, the parameters against each other and the
 * model's internal state, so that no restored state can make a later call
 * misbehave.  Returns false with the reason in why. */
static bool good_state(const instance *in, const unsigned char *buf, size_t size, char *why,
                       size_t len)
{
    state_header h;
    const char *guid = in->guid;
    const unsigned live = S_INSTANTIATED | S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED;
    if (size != state_size(in)) {
        snprintf(why, len, "state has %zu bytes; an FMU state of %s has %zu", size, M->identifier,
                 state_size(in));
        return false;
    }
    memcpy(&h, buf, sizeof h);
    const char *bad = NULL;
    if (h.magic != STATE_MAGIC || h.data_size != M->data_size || h.ext_size != ext_size(in))
        bad = "not an FMU state of this project";
    else if (memchr(h.guid, 0, sizeof h.guid) == NULL || strcmp(h.guid, guid) != 0)
        bad = "state belongs to another FMU (GUID differs)";
    else if (h.state == 0 || ((unsigned)h.state & ~live) || ((unsigned)h.state & ((unsigned)h.state - 1)))
        bad = "state records an invalid instance state";
    else if ((h.dirty != 0 && h.dirty != 1) || (h.stop_defined != 0 && h.stop_defined != 1))
        bad = "state records a flag that is not 0 or 1";
    else if (!isfinite(h.time) || !isfinite(h.start_time) || !(h.time >= h.start_time))
        bad = "state records a time that is not finite or before the start time";
    else if (h.stop_defined && !(isfinite(h.stop_time) && h.stop_time >= h.start_time))
        bad = "state records a stop time that is not finite or before the start time";
    else if (h.dirty && !((unsigned)h.state & (S_INSTANTIATED | S_INIT)))
        bad = "state records unapplied parameters after initialisation";
    if (bad) {
        snprintf(why, len, "%s", bad);
        return false;
    }
    const unsigned char *data = buf + sizeof h;
    if (!variables_in_range(in, data, why, len))
        return false;
    char msg[300] = "";
    if (M->ext && M->ext->check(in->ext, data + M->data_size, h.ext_size, msg, sizeof msg) != 0) {
        snprintf(why, len, "state is inconsistent: %s", msg);
        return false;
    }
    if (h.dirty)
        return true; /* the internal state is recomputed when initialisation ends */
    if (M->check(data, msg, sizeof msg) != 0 || M->validate(data, msg, sizeof msg) != 0) {
        snprintf(why, len, "state is inconsistent: %s", msg);
        return false;
    }
    return true;
}

/* Returns false (the instance is then broken: Error state) only if the
 * part outside the data failed to load the checked bytes. */
static bool read_state(instance *in, const unsigned char *buf, char *why, size_t len)
{
    state_header h;
    memcpy(&h, buf, sizeof h);
    in->state = (fsm_state)h.state;
    in->dirty = h.dirty;
    in->time = h.time;
    in->start_time = h.start_time;
    in->stop_time = h.stop_time;
    in->stop_defined = h.stop_defined;
    memcpy(in->data, buf + sizeof h, M->data_size);
    put_ext(in->data, in->ext);
    return !M->ext ||
           M->ext->load(in->ext, buf + sizeof h + M->data_size, h.ext_size, why, len) == 0;
}

typedef struct {
    size_t size;
    unsigned char bytes[];
} state_blob;

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    CHECK("fmi2GetFMUstate", S_ANY_LIVE);
    if (null_arg(in, "fmi2GetFMUstate", state, "FMUstate", 1))
        return fmi2Error;
    state_blob *b = *state; /* reuse a previous state, as the spec allows */
    if (!b) {
        b = malloc(sizeof *b + state_size(in));
        if (!b)
            return fail(in, "fmi2GetFMUstate", "out of memory");
        b->size = state_size(in);
        *state = b;
    } else if (b->size != state_size(in)) {
        return fail(in, "fmi2GetFMUstate", "the FMUstate to reuse holds %zu bytes; this "
                    "instance's state has %zu (fix: pass a NULL FMUstate)", b->size, state_size(in));
    }
    write_state(in, b->bytes);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    CHECK("fmi2SetFMUstate", S_ANY_LIVE);
    if (null_arg(in, "fmi2SetFMUstate", state, "FMUstate", 1))
        return fmi2Error;
    const state_blob *b = state;
    char why[300];
    if (!good_state(in, b->bytes, b->size, why, sizeof why))
        return fail(in, "fmi2SetFMUstate", "%s", why);
    if (!read_state(in, b->bytes, why, sizeof why))
        return fail(in, "fmi2SetFMUstate", "%s", why);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    CHECK("fmi2FreeFMUstate", S_ANY_LIVE);
    if (state) {
        free(*state);
        *state = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    CHECK("fmi2SerializedFMUstateSize", S_ANY_LIVE);
    if (null_arg(in, "fmi2SerializedFMUstateSize", state, "FMUstate", 1) ||
        null_arg(in, "fmi2SerializedFMUstateSize", size, "size", 1))
        return fmi2Error;
    *size = ((const state_blob *)state)->size;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    CHECK("fmi2SerializeFMUstate", S_ANY_LIVE);
    if (null_arg(in, "fmi2SerializeFMUstate", state, "FMUstate", 1) ||
        null_arg(in, "fmi2SerializeFMUstate", bytes, "serializedState", 1))
        return fmi2Error;
    const state_blob *b = state;
    if (size < b->size)
        return fail(in, "fmi2SerializeFMUstate", "buffer of %zu bytes is too small; need %zu", size,
                    b->size);
    memcpy(bytes, b->bytes, b->size);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state)
{
    CHECK("fmi2DeSerializeFMUstate", S_ANY_LIVE);
    if (null_arg(in, "fmi2DeSerializeFMUstate", bytes, "serializedState", 1) ||
        null_arg(in, "fmi2DeSerializeFMUstate", state, "FMUstate", 1))
        return fmi2Error;
    char why[300];
    if (!good_state(in, (const unsigned char *)bytes, size, why, sizeof why))
        return fail(in, "fmi2DeSerializeFMUstate", "%s", why);
    state_blob *b = malloc(sizeof *b + size);
    if (!b)
        return fail(in, "fmi2DeSerializeFMUstate", "out of memory");
    b->size = size;
    memcpy(b->bytes, bytes, size);
    free(*state);
    *state = b;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    CHECK("fmi2GetDirectionalDerivative", S_READABLE);
    (void)vUnknown, (void)nUnknown, (void)vKnown, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return fail(in, "fmi2GetDirectionalDerivative", "not provided (providesDirectionalDerivative=false)");
}

/* ---- co-simulation ------------------------------------------------------ */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    CHECK("fmi2SetRealInputDerivatives", S_INSTANTIATED | S_INIT | S_STEP_COMPLETE);
    (void)vr, (void)order, (void)value;
    if (n == 0)
        return fmi2OK;
    return fail(in, "fmi2SetRealInputDerivatives", "not supported (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[])
{
    CHECK("fmi2GetRealOutputDerivatives", S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED | S_ERROR);
    (void)vr, (void)order, (void)value;
    if (n == 0)
        return fmi2OK;
    return fail(in, "fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real tc, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    CHECK("fmi2DoStep", S_STEP_COMPLETE);
    (void)noSetFMUStatePriorToCurrentPoint;
    double tol = 1e-9 * (1.0 + fabs(in->time));
    if (!(h > 0) || !isfinite(h))
        return fail(in, "fmi2DoStep", "communicationStepSize = %g; allowed: > 0", h);
    if (!(fabs(tc - in->time) <= tol))
        return fail(in, "fmi2DoStep", "currentCommunicationPoint = %.17g but the FMU is at t = %.17g",
                    tc, in->time);
    if (in->stop_defined && tc + h > in->stop_time + tol)
        return fail(in, "fmi2DoStep", "step to t = %g passes the stopTime %g", tc + h, in->stop_time);
    char msg[300] = "";
    int rc = M->step(in->data, tc, h, msg, sizeof msg);
    if (rc == FMU_STEP_DISCARD) {
        log_msg(in, fmi2Discard, CAT_DISCARD, "fmi2DoStep: at t = %g: %s", tc, msg);
        in->state = S_STEP_FAILED;
        return fmi2Discard;
    }
    if (rc != 0)
        return fail(in, "fmi2DoStep", "at t = %g: %s", tc, msg);
    in->time = tc + h; /* never accumulate h: the importer's time is exact */
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    CHECK("fmi2CancelStep", S_ANY_LIVE);
    return fail(in, "fmi2CancelStep", "no asynchronous step is in progress");
}

static fmi2Status no_status(fmi2Component c, const char *fn)
{
    CHECK(fn, S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED);
    return fail(in, fn, "no asynchronous step status (canRunAsynchronuously=false)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s, (void)value;
    return no_status(c, "fmi2GetStatus");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    CHECK("fmi2GetRealStatus", S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED);
    if (s == fmi2LastSuccessfulTime && value) {
        *value = in->time;
        return fmi2OK;
    }
    return fail(in, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime is available");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s, (void)value;
    return no_status(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    CHECK("fmi2GetBooleanStatus", S_STEP_COMPLETE | S_STEP_FAILED | S_TERMINATED);
    if (s == fmi2Terminated && value) {
        *value = fmi2False;
        return fmi2OK;
    }
    return fail(in, "fmi2GetBooleanStatus", "only fmi2Terminated is available");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s, (void)value;
    return no_status(c, "fmi2GetStringStatus");
}
