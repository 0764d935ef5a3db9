/* The built FMU binaries through their FMI 2.0 C API (dlopen, as any
 * importer would): symbols, GUID check, state machine, range errors, many
 * instances, and FMU state save/serialise/restore mid-run. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_harness.h"

/* Value references follow the variable table of atron_basic.c. */
enum { VR_ALPHA = 4, VR_EPSILON = 5, VR_REWARD = 9, VR_REWARD_ITER = 11, VR_ACTION = 21 };

static fmi2Component started(const fh_fmu *f, const char *name, int seed)
{
    fmi2Component c = f->fmi2Instantiate(name, fmi2CoSimulation, f->guid, "file:///tmp", &fh_callbacks,
                                         fmi2False, fmi2False);
    cr_assert(c, "instantiate: %s", fh_last_log);
    cr_assert_eq(f->fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    cr_assert_eq(f->fmi2EnterInitializationMode(c), fmi2OK);
    fmi2ValueReference vr = 1;
    fmi2Integer s = seed;
    cr_assert_eq(f->fmi2SetInteger(c, &vr, 1, &s), fmi2OK, "%s", fh_last_log);
    cr_assert_eq(f->fmi2ExitInitializationMode(c), fmi2OK, "%s", fh_last_log);
    return c;
}

/* One learning iteration with a scripted reward; returns the action. */
static int iterate(const fh_fmu *f, fmi2Component c, int k)
{
    fmi2ValueReference r = VR_REWARD, ri = VR_REWARD_ITER, a = VR_ACTION;
    fmi2Real reward = 0.01 * ((k * 37) % 11);
    fmi2Integer it = k;
    cr_assert_eq(f->fmi2DoStep(c, 7.0 * k, 7.0, fmi2True), fmi2OK, "%s", fh_last_log);
    fmi2Integer action;
    cr_assert_eq(f->fmi2GetInteger(c, &a, 1, &action), fmi2OK);
    cr_assert_eq(f->fmi2SetReal(c, &r, 1, &reward), fmi2OK);
    cr_assert_eq(f->fmi2SetInteger(c, &ri, 1, &it), fmi2OK);
    return action;
}

Test(fmi, every_cs_function_is_exported)
{
    const char *ids[] = {"atron_basic", "atron_gait_table", "mtran_gait_table"};
    for (size_t i = 0; i < 3; i++) {
        fh_fmu f;
        fh_load(&f, ids[i]); /* asserts each function, naming the one missing */
        cr_assert_eq(fh_n_functions, 34, "FMI 2.0 Co-Simulation has 34 functions");
        fh_unload(&f);
    }
}

Test(fmi, wrong_guid_is_refused_with_a_message)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    fh_last_log[0] = 0;
    fmi2Component c = f.fmi2Instantiate("m0", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                                        "file:///tmp", &fh_callbacks, fmi2False, fmi2False);
    cr_assert_null(c);
    cr_assert(strstr(fh_last_log, "GUID mismatch"), "log: %s", fh_last_log);
    cr_assert(strstr(fh_last_log, f.guid), "the message names the expected GUID: %s", fh_last_log);
    fh_unload(&f);
}

Test(fmi, out_of_range_parameters_are_errors_naming_the_range)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    struct { fmi2ValueReference vr; fmi2Real v; const char *text; } bad[] = {
        {VR_ALPHA, 0.0, "alpha = 0 is out of range; allowed: finite numbers in [1e-06, 1]"},
        {VR_ALPHA, 1.5, "alpha = 1.5 is out of range; allowed: finite numbers in [1e-06, 1]"},
        {VR_EPSILON, -0.5, "epsilon = -0.5 is out of range; allowed: finite numbers in [0, 1]"},
        {VR_EPSILON, 2.0, "epsilon = 2 is out of range; allowed: finite numbers in [0, 1]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fmi2Component c = f.fmi2Instantiate("m", fmi2CoSimulation, f.guid, "", &fh_callbacks, fmi2False, fmi2False);
        cr_assert_eq(f.fmi2SetReal(c, &bad[i].vr, 1, &bad[i].v), fmi2Error);
        cr_assert(strstr(fh_last_log, bad[i].text), "case %zu logged: %s", i, fh_last_log);
        cr_assert_eq(f.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2Error,
                     "an instance in the Error state refuses to go on");
        f.fmi2FreeInstance(c);
    }
    fh_unload(&f);
}

Test(fmi, calls_out_of_order_are_errors)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    fmi2Component c = f.fmi2Instantiate("m", fmi2CoSimulation, f.guid, "", &fh_callbacks, fmi2False, fmi2False);
    cr_assert_eq(f.fmi2DoStep(c, 0, 1, fmi2True), fmi2Error);
    cr_assert(strstr(fh_last_log, "fmi2DoStep: illegal call sequence"), "%s", fh_last_log);
    f.fmi2FreeInstance(c);
    c = started(&f, "m", 1);
    cr_assert_eq(f.fmi2DoStep(c, 5.0, 1, fmi2True), fmi2Error, "the step must start at the FMU's time");
    cr_assert(strstr(fh_last_log, "currentCommunicationPoint"), "%s", fh_last_log);
    f.fmi2FreeInstance(c);
    c = started(&f, "m", 1);
    fmi2ValueReference vr = VR_ALPHA;
    fmi2Real a = 0.5;
    cr_assert_eq(f.fmi2SetReal(c, &vr, 1, &a), fmi2Error);
    cr_assert(strstr(fh_last_log, "parameter alpha is fixed after initialisation"), "%s", fh_last_log);
    f.fmi2FreeInstance(c);
    fh_unload(&f);
}

Test(fmi, many_instances_do_not_interfere)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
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
        f.fmi2FreeInstance(c[i]);
    fh_unload(&f);
}

Test(fmi, state_restores_mid_run_from_serialised_bytes)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    fmi2Component a = started(&f, "a", 5);
    for (int k = 0; k < 40; k++)
        iterate(&f, a, k);
    fmi2FMUstate s = NULL;
    cr_assert_eq(f.fmi2GetFMUstate(a, &s), fmi2OK);
    size_t n;
    cr_assert_eq(f.fmi2SerializedFMUstateSize(a, s, &n), fmi2OK);
    fmi2Byte *bytes = malloc(n);
    cr_assert_eq(f.fmi2SerializeFMUstate(a, s, bytes, n), fmi2OK);
    int expected[60];
    for (int k = 0; k < 60; k++)
        expected[k] = iterate(&f, a, 40 + k);

    fmi2Component b = started(&f, "b", 999); /* another seed: only the state can make it agree */
    fmi2FMUstate t = NULL;
    cr_assert_eq(f.fmi2DeSerializeFMUstate(b, bytes, n, &t), fmi2OK);
    cr_assert_eq(f.fmi2SetFMUstate(b, t), fmi2OK, "%s", fh_last_log);
    for (int k = 0; k < 60; k++)
        cr_assert_eq(iterate(&f, b, 40 + k), expected[k], "iteration %d after restore", 40 + k);

    bytes[0] ^= 0xff; /* a tampered state is refused before anything changes */
    fmi2FMUstate u = NULL;
    cr_assert_eq(f.fmi2DeSerializeFMUstate(b, bytes, n, &u), fmi2Error);
    cr_assert(strstr(fh_last_log, "not an FMU state"), "%s", fh_last_log);
    f.fmi2FreeFMUstate(a, &s);
    f.fmi2FreeFMUstate(b, &t);
    free(bytes);
    f.fmi2FreeInstance(a);
    f.fmi2FreeInstance(b);
    fh_unload(&f);
}
