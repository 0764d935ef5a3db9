/* The built FMU binaries through their FMI 2.0 C API (dlopen, as any
 * importer would): symbols, GUID check, state machine, range errors, many
 * instances, and FMU state save/serialise/restore mid-run. */
#include <criterion/criterion.h>
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

typedef struct {
    void *so;
    char guid[64];
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter_init;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2DoStepTYPE *do_step;
    fmi2SetRealTYPE *set_real;
    fmi2GetRealTYPE *get_real;
    fmi2SetIntegerTYPE *set_int;
    fmi2GetIntegerTYPE *get_int;
    fmi2GetFMUstateTYPE *get_state;
    fmi2SetFMUstateTYPE *set_state;
    fmi2FreeFMUstateTYPE *free_state;
    fmi2SerializedFMUstateSizeTYPE *state_size;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
} fmu;

static char last_log[1024];

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env, (void)name, (void)status, (void)category;
    va_list ap;
    va_start(ap, message);
    vsnprintf(last_log, sizeof last_log, message, ap);
    va_end(ap);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static const char *const all_functions[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"};

static void read_guid(const char *id, char *guid)
{
    char path[512], xml[4096];
    snprintf(path, sizeof path, BUILD_DIR "/stage/%s/modelDescription.xml", id);
    FILE *f = fopen(path, "r");
    cr_assert(f, "cannot open %s (run make fmus)", path);
    size_t n = fread(xml, 1, sizeof xml - 1, f);
    fclose(f);
    xml[n] = 0;
    const char *g = strstr(xml, "guid=\"");
    cr_assert(g);
    g += 6;
    size_t len = (size_t)(strchr(g, '"') - g);
    memcpy(guid, g, len);
    guid[len] = 0;
}

static fmu load(const char *id)
{
    fmu f = {0};
    char path[512];
    snprintf(path, sizeof path, BUILD_DIR "/stage/%s/binaries/linux64/%s.so", id, id);
    f.so = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    cr_assert(f.so, "dlopen %s: %s", path, dlerror());
    read_guid(id, f.guid);
#define SYM(field, name) *(void **)&f.field = dlsym(f.so, name)
    SYM(instantiate, "fmi2Instantiate");
    SYM(free_instance, "fmi2FreeInstance");
    SYM(setup, "fmi2SetupExperiment");
    SYM(enter_init, "fmi2EnterInitializationMode");
    SYM(exit_init, "fmi2ExitInitializationMode");
    SYM(do_step, "fmi2DoStep");
    SYM(set_real, "fmi2SetReal");
    SYM(get_real, "fmi2GetReal");
    SYM(set_int, "fmi2SetInteger");
    SYM(get_int, "fmi2GetInteger");
    SYM(get_state, "fmi2GetFMUstate");
    SYM(set_state, "fmi2SetFMUstate");
    SYM(free_state, "fmi2FreeFMUstate");
    SYM(state_size, "fmi2SerializedFMUstateSize");
    SYM(serialize, "fmi2SerializeFMUstate");
    SYM(deserialize, "fmi2DeSerializeFMUstate");
    return f;
}

/* Value references follow the variable table of atron_basic.c. */
enum { VR_ALPHA = 4, VR_EPSILON = 5, VR_REWARD = 9, VR_REWARD_ITER = 11, VR_ACTION = 21 };

static fmi2Component started(const fmu *f, const char *name, int seed)
{
    fmi2Component c = f->instantiate(name, fmi2CoSimulation, f->guid, "file:///tmp", &callbacks,
                                     fmi2False, fmi2False);
    cr_assert(c, "instantiate: %s", last_log);
    cr_assert_eq(f->setup(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    cr_assert_eq(f->enter_init(c), fmi2OK);
    fmi2ValueReference vr = 1;
    fmi2Integer s = seed;
    cr_assert_eq(f->set_int(c, &vr, 1, &s), fmi2OK, "%s", last_log);
    cr_assert_eq(f->exit_init(c), fmi2OK, "%s", last_log);
    return c;
}

/* One learning iteration with a scripted reward; returns the action. */
static int iterate(const fmu *f, fmi2Component c, int k)
{
    fmi2ValueReference r = VR_REWARD, ri = VR_REWARD_ITER, a = VR_ACTION;
    fmi2Real reward = 0.01 * ((k * 37) % 11);
    fmi2Integer it = k;
    cr_assert_eq(f->do_step(c, 7.0 * k, 7.0, fmi2True), fmi2OK, "%s", last_log);
    fmi2Integer action;
    cr_assert_eq(f->get_int(c, &a, 1, &action), fmi2OK);
    cr_assert_eq(f->set_real(c, &r, 1, &reward), fmi2OK);
    cr_assert_eq(f->set_int(c, &ri, 1, &it), fmi2OK);
    return action;
}

Test(fmi, every_cs_function_is_exported)
{
    const char *ids[] = {"atron_basic", "atron_gait_table", "mtran_gait_table"};
    for (size_t i = 0; i < 3; i++) {
        fmu f = load(ids[i]);
        for (size_t k = 0; k < sizeof all_functions / sizeof all_functions[0]; k++)
            cr_assert(dlsym(f.so, all_functions[k]), "%s lacks %s", ids[i], all_functions[k]);
    }
}

Test(fmi, wrong_guid_is_refused_with_a_message)
{
    fmu f = load("atron_basic");
    last_log[0] = 0;
    fmi2Component c = f.instantiate("m0", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                                    "file:///tmp", &callbacks, fmi2False, fmi2False);
    cr_assert_null(c);
    cr_assert(strstr(last_log, "GUID mismatch"), "log: %s", last_log);
    cr_assert(strstr(last_log, f.guid), "the message names the expected GUID: %s", last_log);
}

Test(fmi, out_of_range_parameters_are_errors_naming_the_range)
{
    fmu f = load("atron_basic");
    struct { fmi2ValueReference vr; fmi2Real v; const char *text; } bad[] = {
        {VR_ALPHA, 0.0, "alpha = 0 is out of range; allowed: finite numbers in [1e-06, 1]"},
        {VR_ALPHA, 1.5, "alpha = 1.5 is out of range; allowed: finite numbers in [1e-06, 1]"},
        {VR_EPSILON, -0.5, "epsilon = -0.5 is out of range; allowed: finite numbers in [0, 1]"},
        {VR_EPSILON, 2.0, "epsilon = 2 is out of range; allowed: finite numbers in [0, 1]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fmi2Component c = f.instantiate("m", fmi2CoSimulation, f.guid, "", &callbacks, fmi2False, fmi2False);
        cr_assert_eq(f.set_real(c, &bad[i].vr, 1, &bad[i].v), fmi2Error);
        cr_assert(strstr(last_log, bad[i].text), "case %zu logged: %s", i, last_log);
        cr_assert_eq(f.setup(c, fmi2False, 0, 0, fmi2False, 0), fmi2Error,
                     "an instance in the Error state refuses to go on");
        f.free_instance(c);
    }
}

Test(fmi, calls_out_of_order_are_errors)
{
    fmu f = load("atron_basic");
    fmi2Component c = f.instantiate("m", fmi2CoSimulation, f.guid, "", &callbacks, fmi2False, fmi2False);
    cr_assert_eq(f.do_step(c, 0, 1, fmi2True), fmi2Error);
    cr_assert(strstr(last_log, "fmi2DoStep: illegal call sequence"), "%s", last_log);
    f.free_instance(c);
    c = started(&f, "m", 1);
    cr_assert_eq(f.do_step(c, 5.0, 1, fmi2True), fmi2Error, "the step must start at the FMU's time");
    cr_assert(strstr(last_log, "currentCommunicationPoint"), "%s", last_log);
    f.free_instance(c);
    c = started(&f, "m", 1);
    fmi2ValueReference vr = VR_ALPHA;
    fmi2Real a = 0.5;
    cr_assert_eq(f.set_real(c, &vr, 1, &a), fmi2Error);
    cr_assert(strstr(last_log, "parameter alpha is fixed after initialisation"), "%s", last_log);
    f.free_instance(c);
}

Test(fmi, many_instances_do_not_interfere)
{
    fmu f = load("atron_basic");
    enum { N = 100 };
    fmi2Component c[N];
    int first[N];
    for (int i = 0; i < N; i++)
        c[i] = started(&f, "m", i % 10);
    for (int k = 0; k < 30; k++)
        for (int i = 0; i < N; i++) {
            int a = iterate(&f, c[i], k);
            if (i < 10)
                first[i] = a;
            else
                cr_assert_eq(a, first[i % 10], "instance %d differs from its twin", i);
        }
    for (int i = 0; i < N; i++)
        f.free_instance(c[i]);
}

Test(fmi, state_restores_mid_run_from_serialised_bytes)
{
    fmu f = load("atron_basic");
    fmi2Component a = started(&f, "a", 5);
    for (int k = 0; k < 40; k++)
        iterate(&f, a, k);
    fmi2FMUstate s = NULL;
    cr_assert_eq(f.get_state(a, &s), fmi2OK);
    size_t n;
    cr_assert_eq(f.state_size(a, s, &n), fmi2OK);
    fmi2Byte *bytes = malloc(n);
    cr_assert_eq(f.serialize(a, s, bytes, n), fmi2OK);
    int expected[60];
    for (int k = 0; k < 60; k++)
        expected[k] = iterate(&f, a, 40 + k);

    fmi2Component b = started(&f, "b", 999); /* another seed: only the state can make it agree */
    fmi2FMUstate t = NULL;
    cr_assert_eq(f.deserialize(b, bytes, n, &t), fmi2OK);
    cr_assert_eq(f.set_state(b, t), fmi2OK, "%s", last_log);
    for (int k = 0; k < 60; k++)
        cr_assert_eq(iterate(&f, b, 40 + k), expected[k], "iteration %d after restore", 40 + k);

    bytes[0] ^= 0xff; /* a tampered state is refused before anything changes */
    fmi2FMUstate u = NULL;
    cr_assert_eq(f.deserialize(b, bytes, n, &u), fmi2Error);
    cr_assert(strstr(last_log, "not an FMU state"), "%s", last_log);
    f.free_state(a, &s);
    f.free_state(b, &t);
    free(bytes);
    f.free_instance(a);
    f.free_instance(b);
}
