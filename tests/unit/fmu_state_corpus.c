/* A tampered-state corpus against one FMU binary (dlopen, as an importer).
 *
 * Built once per FMU (FMU_ID), linked with that FMU's variable table so
 * that it knows where each variable sits in a serialised state.  A real
 * state is taken mid-run, then damaged: truncated and lengthened, every
 * header field broken, every variable set out of its declared range, every
 * byte of the model data overwritten, and random data.  Each damaged state
 * must either be refused by fmi2DeSerializeFMUstate with fmi2Error and a
 * message, or, if it is a state the FMU could have reached (a byte that
 * does not matter), restore and step on without fault; `make test-asan`
 * runs it under AddressSanitizer and UBSan, which turn any bad read or
 * undefined arithmetic into a failure. */
#include <criterion/criterion.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_harness.h"
#include "fmu_model.h"

#define M (&fmu_the_model)

/* The FMU's functions (fmu_harness.h) and what the corpus keeps with them. */
typedef struct {
    fh_fmu api;
    fmi2Component reused; /* one instance for the many cases, reset each time */
    fmi2ValueReference vr_reward, vr_reward_count, vr_msg_in1, vr_iteration;
} fmu;

static fmu load(void)
{
    fmu f = {0};
    fh_load(&f.api, FMU_ID);
    char guid[40];
    fmu_guid(M, guid);
    cr_assert_str_eq(f.api.guid, guid, "%s: the staged binary is not of these sources (make fmus)", FMU_ID);
    f.vr_reward = fh_vr(&f.api, "reward");
    f.vr_reward_count = fh_vr(&f.api, "reward_count");
    f.vr_msg_in1 = fh_vr(&f.api, "msg_in[1]");
    f.vr_iteration = fh_vr(&f.api, "iteration");
    return f;
}

static fmi2Component started(const fmu *f)
{
    fmi2Component c = f->api.fmi2Instantiate("m", fmi2CoSimulation, f->api.guid, "", &fh_callbacks, fmi2False, fmi2False);
    cr_assert(c);
    cr_assert_eq(f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    cr_assert_eq(f->api.fmi2EnterInitializationMode(c), fmi2OK);
    cr_assert_eq(f->api.fmi2ExitInitializationMode(c), fmi2OK);
    return c;
}

static double step_size(void)
{
    return M->default_step;
}

/* Steps with a reward every 20 steps and SYNC words on connector 1. */
static fmi2Status run(const fmu *f, fmi2Component c, double *t, int steps)
{
    fmi2ValueReference r = f->vr_reward, ri = f->vr_reward_count, m1 = f->vr_msg_in1,
                       it = f->vr_iteration;
    for (int k = 0; k < steps; k++) {
        fmi2Integer iteration;
        if (f->api.fmi2GetInteger(c, &it, 1, &iteration) != fmi2OK)
            return fmi2Error;
        /* A damaged but accepted state may count near INT32_MAX; the
         * reward count (iteration + 1) must stay an int32. */
        if (k % 20 == 19 && iteration < INT32_MAX - 1) {
            fmi2Real reward = 0.01 * (k % 7);
            fmi2Integer n = iteration + 1;
            if (f->api.fmi2SetReal(c, &r, 1, &reward) != fmi2OK || f->api.fmi2SetInteger(c, &ri, 1, &n) != fmi2OK)
                return fmi2Error;
        }
        fmi2Integer word = k % 37 == 5 ? (fmi2Integer)((1u << 24) | (((uint32_t)iteration + 1u) & 0xffffffu)) : 0;
        if (f->api.fmi2SetInteger(c, &m1, 1, &word) != fmi2OK)
            return fmi2Error;
        fmi2Status s = f->api.fmi2DoStep(c, *t, step_size(), fmi2True);
        if (s != fmi2OK)
            return s;
        *t += step_size();
    }
    return fmi2OK;
}

typedef struct {
    unsigned char *bytes;
    size_t size;
    size_t header; /* bytes before the model data */
    double time;
} blob;

/* A real state, serialised after 300 steps. */
static blob good_state(const fmu *f)
{
    fmi2Component c = started(f);
    blob b = {0};
    cr_assert_eq(run(f, c, &b.time, 300), fmi2OK, "%s", fh_last_log);
    fmi2FMUstate s = NULL;
    cr_assert_eq(f->api.fmi2GetFMUstate(c, &s), fmi2OK);
    cr_assert_eq(f->api.fmi2SerializedFMUstateSize(c, s, &b.size), fmi2OK);
    b.bytes = malloc(b.size);
    cr_assert(b.bytes);
    cr_assert_eq(f->api.fmi2SerializeFMUstate(c, s, (fmi2Byte *)b.bytes, b.size), fmi2OK);
    cr_assert_eq(f->api.fmi2FreeFMUstate(c, &s), fmi2OK);
    f->api.fmi2FreeInstance(c);
    cr_assert_geq(b.size, M->data_size);
    b.header = b.size - M->data_size;
    return b;
}

/* Tries a state in a fresh instance: 1 if refused (fmi2Error, a message,
 * and the instance's own state untouched), 0 if accepted, in which case
 * it restores and must step on like any state the FMU can reach. */
static int try_state(fmu *f, const blob *good, const unsigned char *bytes, size_t size)
{
    if (!f->reused)
        f->reused = f->api.fmi2Instantiate("m", fmi2CoSimulation, f->api.guid, "", &fh_callbacks, fmi2False, fmi2False);
    fmi2Component c = f->reused;
    cr_assert(c);
    cr_assert_eq(f->api.fmi2Reset(c), fmi2OK);
    cr_assert_eq(f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    cr_assert_eq(f->api.fmi2EnterInitializationMode(c), fmi2OK);
    cr_assert_eq(f->api.fmi2ExitInitializationMode(c), fmi2OK);
    fmi2FMUstate s = NULL;
    fh_last_log[0] = 0;
    fmi2Status st = f->api.fmi2DeSerializeFMUstate(c, (const fmi2Byte *)bytes, size, &s);
    if (st != fmi2OK) {
        cr_assert_eq(st, fmi2Error);
        cr_assert(strstr(fh_last_log, "fmi2DeSerializeFMUstate: "), "no message: %s", fh_last_log);
        cr_assert_null(s, "a refused state must not be handed out");
        return 1;
    }
    cr_assert_eq(f->api.fmi2SetFMUstate(c, s), fmi2OK, "deserialised but not restorable: %s", fh_last_log);
    double t = good->time;
    fmi2Status r = run(f, c, &t, 25);
    cr_assert(r == fmi2OK || r == fmi2Discard, "an accepted state failed to step: %s", fh_last_log);
    f->api.fmi2FreeFMUstate(c, &s);
    return 0;
}

static void release(fmu *f, blob *b)
{
    if (f->reused)
        f->api.fmi2FreeInstance(f->reused);
    f->reused = NULL;
    free(b->bytes);
    b->bytes = NULL;
    fh_unload(&f->api);
}

static unsigned char *copy(const blob *b)
{
    unsigned char *p = malloc(b->size + 16);
    cr_assert(p);
    memcpy(p, b->bytes, b->size);
    return p;
}

Test(state_corpus, the_real_state_restores)
{
    fmu f = load();
    blob b = good_state(&f);
    cr_assert_eq(try_state(&f, &b, b.bytes, b.size), 0, "%s", fh_last_log);
    release(&f, &b);
}

Test(state_corpus, truncated_or_lengthened_states_are_refused)
{
    fmu f = load();
    blob b = good_state(&f);
    unsigned char *p = copy(&b);
    size_t sizes[] = {0, 1, 4, b.header - 1, b.header, b.header + 1, b.size / 2, b.size - 1, b.size + 1,
                      b.size + 16};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        cr_assert_eq(try_state(&f, &b, p, sizes[i]), 1, "size %zu accepted", sizes[i]);
        cr_assert(strstr(fh_last_log, "bytes"), "%s", fh_last_log);
    }
    free(p);
    release(&f, &b);
}

/* The header as fmi2_functions.c writes it: magic, data size, GUID[40],
 * instance state, dirty, time, start time, stop time, stop_defined. */
Test(state_corpus, every_header_field_is_checked)
{
    fmu f = load();
    blob b = good_state(&f);
    struct { size_t at; int32_t value; const char *why; } ints[] = {
        {0, 0x12345678, "not an FMU state"}, {4, 7, "not an FMU state"},
        {48, 0, "invalid instance state"}, {48, 3, "invalid instance state"},
        {48, 1 << 5, "invalid instance state"}, {48, 1 << 6, "invalid instance state"},
        {48, -1, "invalid instance state"}, {52, 2, "not 0 or 1"}, {52, 1, "unapplied parameters"},
        {80, 2, "not 0 or 1"}};
    for (size_t i = 0; i < sizeof ints / sizeof ints[0]; i++) {
        unsigned char *p = copy(&b);
        memcpy(p + ints[i].at, &ints[i].value, sizeof ints[i].value);
        cr_assert_eq(try_state(&f, &b, p, b.size), 1, "header int at %zu = %d accepted", ints[i].at,
                     ints[i].value);
        cr_assert(strstr(fh_last_log, ints[i].why), "at %zu: %s", ints[i].at, fh_last_log);
        free(p);
    }
    unsigned char *p = copy(&b);
    p[8 + 3] ^= 1; /* one GUID character */
    cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    cr_assert(strstr(fh_last_log, "GUID"), "%s", fh_last_log);
    memset(p + 8, 'x', 40); /* no terminator */
    cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    free(p);
    double times[][2] = {{NAN, 0}, {INFINITY, 0}, {-1, 0}, {1, 2}};
    for (size_t i = 0; i < sizeof times / sizeof times[0]; i++) {
        p = copy(&b);
        memcpy(p + 56, &times[i][0], sizeof(double));
        memcpy(p + 64, &times[i][1], sizeof(double));
        cr_assert_eq(try_state(&f, &b, p, b.size), 1, "time %g start %g accepted", times[i][0],
                     times[i][1]);
        cr_assert(strstr(fh_last_log, "time"), "%s", fh_last_log);
        free(p);
    }
    release(&f, &b);
}

static int bad_values(const fmu_var *v, double *out)
{
    const fmu_var_group *g = v->group;
    int n = 0;
    if (g->type == FMU_REAL) {
        out[n++] = NAN;
        out[n++] = INFINITY;
        out[n++] = -INFINITY;
        if (g->min > -DBL_MAX)
            out[n++] = nextafter(g->min, -INFINITY);
        if (g->max < DBL_MAX)
            out[n++] = nextafter(g->max, INFINITY);
    } else {
        if (g->min > INT32_MIN)
            out[n++] = g->min - 1;
        if (g->max < INT32_MAX)
            out[n++] = g->max + 1;
        out[n++] = INT32_MIN == g->min ? 0.5 : INT32_MIN; /* 0.5 cannot be written: skipped */
    }
    return n;
}

Test(state_corpus, every_variable_out_of_its_range_is_refused_naming_it)
{
    fmu f = load();
    blob b = good_state(&f);
    size_t n = fmu_var_count(M), tried = 0;
    for (uint32_t vr = 0; vr < n; vr++) {
        fmu_var v;
        char name[96];
        double bad[8];
        fmu_var_lookup(M, vr, &v);
        fmu_var_name(&v, name, sizeof name);
        int nb = bad_values(&v, bad);
        for (int i = 0; i < nb; i++) {
            if (v.group->type == FMU_INTEGER && bad[i] != floor(bad[i]))
                continue;
            unsigned char *p = copy(&b);
            fmu_var_put(&v, p + b.header, bad[i]);
            cr_assert_eq(try_state(&f, &b, p, b.size), 1, "%s = %g accepted", name, bad[i]);
            char expect[128];
            snprintf(expect, sizeof expect, "state holds %s = ", name);
            cr_assert(strstr(fh_last_log, expect), "%s = %g: %s", name, bad[i], fh_last_log);
            tried++;
            free(p);
        }
    }
    cr_assert_gt(tried, n, "too few cases");
    release(&f, &b);
}

/* The issue's own case: atron_basic's connector count -1, then all data
 * bytes 0xFF; both crashed fmi2DoStep before they were checked. */
Test(state_corpus, negative_connector_count_and_all_ff_data_are_refused)
{
    fmu f = load();
    blob b = good_state(&f);
    fmu_var v;
    cr_assert_eq(fmu_var_lookup(M, fh_vr(&f.api, "connectors"), &v), 0);
    unsigned char *p = copy(&b);
    fmu_var_put(&v, p + b.header, -1);
    cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    cr_assert(strstr(fh_last_log, "connectors = -1"), "%s", fh_last_log);
    fmu_var_put(&v, p + b.header, v.group->max + 1);
    cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    memset(p + b.header, 0xff, M->data_size);
    cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    free(p);
    release(&f, &b);
}

/* Every byte of the model data, including the learner state outside the
 * variable table, overwritten with a few values: refused, or harmless. */
Test(state_corpus, every_data_byte_overwritten_is_refused_or_harmless, .timeout = 600)
{
    fmu f = load();
    blob b = good_state(&f);
    const unsigned char values[] = {0x00, 0x80, 0xff};
    size_t refused = 0, cases = 0;
    unsigned char *p = copy(&b);
    for (size_t at = b.header; at < b.size; at++) {
        for (size_t i = 0; i < sizeof values; i++) {
            if (b.bytes[at] == values[i])
                continue;
            p[at] = values[i];
            refused += (size_t)try_state(&f, &b, p, b.size);
            cases++;
        }
        p[at] = b.bytes[at];
    }
    cr_log_info("%s: %zu of %zu one-byte changes refused", FMU_ID, refused, cases);
    cr_assert_gt(refused, 0);
    free(p);
    release(&f, &b);
}

Test(state_corpus, random_data_is_refused_or_harmless)
{
    fmu f = load();
    blob b = good_state(&f);
    unsigned char *p = copy(&b);
    uint64_t x = 0x9e3779b97f4a7c15ULL;
    int refused = 0;
    for (int trial = 0; trial < 200; trial++) {
        for (size_t at = b.header; at < b.size; at++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            p[at] = (unsigned char)x;
        }
        refused += try_state(&f, &b, p, b.size);
    }
    cr_assert_eq(refused, 200, "random data is never a state the FMU could reach");
    for (int trial = 0; trial < 50; trial++) { /* random whole blobs, header too */
        for (size_t at = 0; at < b.size; at++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            p[at] = (unsigned char)x;
        }
        cr_assert_eq(try_state(&f, &b, p, b.size), 1);
    }
    free(p);
    release(&f, &b);
}
