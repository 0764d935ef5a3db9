/* The FMI 2.0 Co-Simulation state machine, call by call: every function of
 * the interface in every state an instance of ours can be in, against the
 * spec's table of allowed calls (FMI 2.0.5, section 4.2.4, "Co-Simulation
 * state machine"; /work/shared/reference/fmi2-notes.md, "Call sequence").
 * The expectation is written from the table, not read from the FMU: a call
 * the table allows must not fail as an illegal call sequence (and returns
 * fmi2OK where the FMU provides the function); a call it forbids returns
 * fmi2Error with a message naming the function.
 *
 * The gait-table FMU is used because its step can be refused (a step longer
 * than one table row is an fmi2Discard), which is the only way into
 * StepFailed; the layer under test (controller_fmu/fmi) is shared by every
 * controller FMU.  StepInProgress, StepCanceled and Fatal are never entered
 * by these synchronous controllers. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_harness.h"

#define ID "atron_gait_table"

typedef enum { ST_INSTANTIATED, ST_INIT, ST_STEP_COMPLETE, ST_STEP_FAILED, ST_TERMINATED, ST_ERROR, N_ST } st;
static const char *const st_name[N_ST] = {"Instantiated", "InitializationMode", "StepComplete",
                                          "StepFailed", "Terminated", "Error"};
enum { I = 1 << ST_INSTANTIATED, N = 1 << ST_INIT, C = 1 << ST_STEP_COMPLETE, F = 1 << ST_STEP_FAILED,
       T = 1 << ST_TERMINATED, E = 1 << ST_ERROR };

static fh_fmu fmu;
static fmi2ValueReference vr_reward, vr_reward_iteration, vr_alpha, vr_iteration;
static unsigned n_variables; /* ScalarVariables in modelDescription.xml */
/* A state of another instance, in StepComplete, and its serialised bytes. */
static fmi2Component helper;
static fmi2FMUstate helper_state;
static fmi2Byte helper_bytes[1 << 16];
static size_t helper_n;

static fmi2Component instantiate(void)
{
    fmi2Component c = fmu.fmi2Instantiate("m", fmi2CoSimulation, fmu.guid, "", &fh_callbacks, fmi2False, fmi2False);
    cr_assert(c, "instantiate: %s", fh_last_log);
    return c;
}

/* A fresh instance brought into state s by the spec's own calls. */
static fmi2Component in_state(st s)
{
    fmi2Component c = instantiate();
    if (s == ST_INSTANTIATED)
        return c;
    cr_assert_eq(fmu.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK, "%s", fh_last_log);
    cr_assert_eq(fmu.fmi2EnterInitializationMode(c), fmi2OK, "%s", fh_last_log);
    if (s == ST_INIT)
        return c;
    cr_assert_eq(fmu.fmi2ExitInitializationMode(c), fmi2OK, "%s", fh_last_log);
    if (s == ST_STEP_FAILED)
        cr_assert_eq(fmu.fmi2DoStep(c, 0, 1000, fmi2True), fmi2Discard, "a step of 1000 s: %s", fh_last_log);
    else if (s == ST_TERMINATED)
        cr_assert_eq(fmu.fmi2Terminate(c), fmi2OK, "%s", fh_last_log);
    else if (s == ST_ERROR) {
        fmi2ValueReference bad = 99999;
        fmi2Real x = 0;
        cr_assert_eq(fmu.fmi2SetReal(c, &bad, 1, &x), fmi2Error, "an unknown value reference");
    }
    return c;
}

static void setup(void)
{
    fh_load(&fmu, ID);
    vr_reward = fh_vr(&fmu, "reward");
    /* the reward's number: reward_count (0 = none yet), before it reward_iteration */
    if (!fh_find_vr(&fmu, "reward_count", &vr_reward_iteration))
        vr_reward_iteration = fh_vr(&fmu, "reward_iteration");
    vr_alpha = fh_vr(&fmu, "alpha");
    vr_iteration = fh_vr(&fmu, "iteration");
    n_variables = fh_variable_count(&fmu);
    helper = in_state(ST_STEP_COMPLETE);
    cr_assert_eq(fmu.fmi2GetFMUstate(helper, &helper_state), fmi2OK, "%s", fh_last_log);
    cr_assert_eq(fmu.fmi2SerializedFMUstateSize(helper, helper_state, &helper_n), fmi2OK);
    cr_assert(helper_n <= sizeof helper_bytes);
    cr_assert_eq(fmu.fmi2SerializeFMUstate(helper, helper_state, helper_bytes, helper_n), fmi2OK);
}

static void teardown(void)
{
    fmu.fmi2FreeFMUstate(helper, &helper_state);
    fmu.fmi2FreeInstance(helper);
    fh_unload(&fmu);
}

TestSuite(fmi_states, .init = setup, .fini = teardown);

/* One call of a function with arguments that are valid whenever the call
 * is allowed. */
typedef fmi2Status (*call_fn)(fmi2Component c);

static fmi2Status c_set_debug_logging(fmi2Component c) { return fmu.fmi2SetDebugLogging(c, fmi2True, 0, NULL); }
static fmi2Status c_setup(fmi2Component c) { return fmu.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0); }
static fmi2Status c_enter(fmi2Component c) { return fmu.fmi2EnterInitializationMode(c); }
static fmi2Status c_exit(fmi2Component c) { return fmu.fmi2ExitInitializationMode(c); }
static fmi2Status c_terminate(fmi2Component c) { return fmu.fmi2Terminate(c); }
static fmi2Status c_reset(fmi2Component c) { return fmu.fmi2Reset(c); }
static fmi2Status c_get_real(fmi2Component c)
{
    fmi2Real x;
    return fmu.fmi2GetReal(c, &vr_alpha, 1, &x);
}
static fmi2Status c_get_integer(fmi2Component c)
{
    fmi2Integer x;
    return fmu.fmi2GetInteger(c, &vr_iteration, 1, &x);
}
static fmi2Status c_get_boolean(fmi2Component c) { return fmu.fmi2GetBoolean(c, NULL, 0, NULL); }
static fmi2Status c_get_string(fmi2Component c) { return fmu.fmi2GetString(c, NULL, 0, NULL); }
static fmi2Status c_set_real(fmi2Component c)
{
    fmi2Real x = 0.25;
    return fmu.fmi2SetReal(c, &vr_reward, 1, &x);
}
static fmi2Status c_set_integer(fmi2Component c)
{
    fmi2Integer x = 0;
    return fmu.fmi2SetInteger(c, &vr_reward_iteration, 1, &x);
}
static fmi2Status c_set_boolean(fmi2Component c) { return fmu.fmi2SetBoolean(c, NULL, 0, NULL); }
static fmi2Status c_set_string(fmi2Component c) { return fmu.fmi2SetString(c, NULL, 0, NULL); }
static fmi2Status c_get_state(fmi2Component c)
{
    fmi2FMUstate s = NULL;
    fmi2Status st = fmu.fmi2GetFMUstate(c, &s);
    if (s)
        fmu.fmi2FreeFMUstate(helper, &s);
    return st;
}
static fmi2Status c_set_state(fmi2Component c) { return fmu.fmi2SetFMUstate(c, helper_state); }
static fmi2Status c_free_state(fmi2Component c)
{
    fmi2FMUstate s = NULL; /* freeing NULL does nothing (FMI 2.0, 2.1.8) */
    return fmu.fmi2FreeFMUstate(c, &s);
}
static fmi2Status c_state_size(fmi2Component c)
{
    size_t n;
    return fmu.fmi2SerializedFMUstateSize(c, helper_state, &n);
}
static fmi2Status c_serialize(fmi2Component c)
{
    static fmi2Byte buf[1 << 16];
    return fmu.fmi2SerializeFMUstate(c, helper_state, buf, helper_n);
}
static fmi2Status c_deserialize(fmi2Component c)
{
    fmi2FMUstate s = NULL;
    fmi2Status st = fmu.fmi2DeSerializeFMUstate(c, helper_bytes, helper_n, &s);
    if (s)
        fmu.fmi2FreeFMUstate(helper, &s);
    return st;
}
static fmi2Status c_directional(fmi2Component c)
{
    return fmu.fmi2GetDirectionalDerivative(c, NULL, 0, NULL, 0, NULL, NULL);
}
static fmi2Status c_set_input_derivatives(fmi2Component c)
{
    return fmu.fmi2SetRealInputDerivatives(c, NULL, 0, NULL, NULL);
}
static fmi2Status c_get_output_derivatives(fmi2Component c)
{
    return fmu.fmi2GetRealOutputDerivatives(c, NULL, 0, NULL, NULL);
}
static fmi2Status c_do_step(fmi2Component c) { return fmu.fmi2DoStep(c, 0, 0.01, fmi2True); }
static fmi2Status c_cancel(fmi2Component c) { return fmu.fmi2CancelStep(c); }
static fmi2Status c_status(fmi2Component c)
{
    fmi2Status s;
    return fmu.fmi2GetStatus(c, fmi2DoStepStatus, &s);
}
static fmi2Status c_real_status(fmi2Component c)
{
    fmi2Real t;
    return fmu.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
}
static fmi2Status c_integer_status(fmi2Component c)
{
    fmi2Integer x;
    return fmu.fmi2GetIntegerStatus(c, fmi2DoStepStatus, &x);
}
static fmi2Status c_boolean_status(fmi2Component c)
{
    fmi2Boolean b;
    return fmu.fmi2GetBooleanStatus(c, fmi2Terminated, &b);
}
static fmi2Status c_string_status(fmi2Component c)
{
    fmi2String s;
    return fmu.fmi2GetStringStatus(c, fmi2PendingStatus, &s);
}

/* The spec's table (states where the call is allowed) and whether the FMU
 * provides the function (an allowed call then returns fmi2OK); the FMU
 * declares no directional derivatives and no asynchronous steps. */
static const struct {
    const char *name;
    call_fn call;
    unsigned allowed;
    int provided;
} table[] = {
    {"fmi2SetDebugLogging", c_set_debug_logging, I | N | C | F | T | E, 1},
    {"fmi2SetupExperiment", c_setup, I, 1},
    {"fmi2EnterInitializationMode", c_enter, I, 1},
    {"fmi2ExitInitializationMode", c_exit, N, 1},
    {"fmi2Terminate", c_terminate, C | F, 1},
    {"fmi2Reset", c_reset, I | N | C | F | T | E, 1},
    {"fmi2GetReal", c_get_real, N | C | F | T | E, 1},
    {"fmi2GetInteger", c_get_integer, N | C | F | T | E, 1},
    {"fmi2GetBoolean", c_get_boolean, N | C | F | T | E, 1},
    {"fmi2GetString", c_get_string, N | C | F | T | E, 1},
    {"fmi2SetReal", c_set_real, I | N | C, 1},
    {"fmi2SetInteger", c_set_integer, I | N | C, 1},
    {"fmi2SetBoolean", c_set_boolean, I | N | C, 1},
    {"fmi2SetString", c_set_string, I | N | C, 1},
    {"fmi2GetFMUstate", c_get_state, I | N | C | F | T | E, 1},
    {"fmi2SetFMUstate", c_set_state, I | N | C | F | T | E, 1},
    {"fmi2FreeFMUstate", c_free_state, I | N | C | F | T | E, 1},
    {"fmi2SerializedFMUstateSize", c_state_size, I | N | C | F | T | E, 1},
    {"fmi2SerializeFMUstate", c_serialize, I | N | C | F | T | E, 1},
    {"fmi2DeSerializeFMUstate", c_deserialize, I | N | C | F | T | E, 1},
    {"fmi2GetDirectionalDerivative", c_directional, N | C | F | T | E, 0},
    {"fmi2SetRealInputDerivatives", c_set_input_derivatives, I | N | C, 1},
    {"fmi2GetRealOutputDerivatives", c_get_output_derivatives, C | F | T | E, 1},
    {"fmi2DoStep", c_do_step, C, 1},
    {"fmi2CancelStep", c_cancel, 0, 0}, /* only in StepInProgress */
    {"fmi2GetStatus", c_status, C | F | T, 0},
    {"fmi2GetRealStatus", c_real_status, C | F | T, 1},
    {"fmi2GetIntegerStatus", c_integer_status, C | F | T, 0},
    {"fmi2GetBooleanStatus", c_boolean_status, C | F | T, 1},
    {"fmi2GetStringStatus", c_string_status, C | F | T, 0},
};

Test(fmi_states, every_function_in_every_state_follows_the_spec_table)
{
    int checked = 0;
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        for (int s = 0; s < N_ST; s++) {
            fmi2Component c = in_state((st)s);
            fh_last_log[0] = 0;
            fmi2Status got = table[k].call(c);
            int legal = (table[k].allowed >> s) & 1;
            if (legal) {
                cr_expect(!strstr(fh_last_log, "illegal call sequence"), "%s in %s is allowed: %s",
                          table[k].name, st_name[s], fh_last_log);
                if (table[k].provided)
                    cr_expect_eq(got, fmi2OK, "%s in %s returned %d: %s", table[k].name, st_name[s], got,
                                 fh_last_log);
                else
                    cr_expect_eq(got, fmi2Error, "%s in %s: not provided", table[k].name, st_name[s]);
            } else {
                cr_expect_eq(got, fmi2Error, "%s in %s must be refused, returned %d", table[k].name,
                             st_name[s], got);
                cr_expect(strstr(fh_last_log, table[k].name), "%s in %s: the message names it: %s",
                          table[k].name, st_name[s], fh_last_log);
            }
            fmu.fmi2FreeInstance(c);
            checked++;
        }
    cr_expect_eq(checked, 30 * N_ST);
}

/* The transitions themselves: each call lands in the state the table's
 * next calls assume. */
Test(fmi_states, transitions_lead_to_the_spec_states)
{
    fmi2Component c = in_state(ST_TERMINATED);
    cr_expect_eq(c_do_step(c), fmi2Error, "no step after fmi2Terminate");
    cr_expect_eq(c_reset(c), fmi2OK);
    cr_expect_eq(c_setup(c), fmi2OK, "fmi2Reset goes back to Instantiated");
    cr_expect_eq(c_enter(c), fmi2OK);
    cr_expect_eq(c_do_step(c), fmi2Error, "no step in Initialization Mode");
    fmu.fmi2FreeInstance(c);

    c = in_state(ST_INIT);
    cr_expect_eq(c_exit(c), fmi2OK);
    cr_expect_eq(c_do_step(c), fmi2OK, "fmi2ExitInitializationMode goes to StepComplete");
    fmi2Real t = -1;
    cr_expect_eq(fmu.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t), fmi2OK);
    cr_expect_float_eq(t, 0.01, 1e-12, "the last successful time is the step's end: %g", t);
    cr_expect_eq(fmu.fmi2DoStep(c, 0.01, 1000, fmi2True), fmi2Discard);
    cr_expect_eq(c_do_step(c), fmi2Error, "no step after a discarded one (StepFailed)");
    fmu.fmi2FreeInstance(c);

    c = in_state(ST_ERROR);
    cr_expect_eq(c_do_step(c), fmi2Error, "an instance in Error does not step");
    cr_expect_eq(c_set_state(c), fmi2OK, "fmi2SetFMUstate recovers from Error");
    cr_expect_eq(c_do_step(c), fmi2OK, "the restored state (StepComplete at t = 0) steps: %s", fh_last_log);
    fmu.fmi2FreeInstance(c);
    fmu.fmi2FreeInstance(NULL); /* does nothing (FMI 2.0, 2.1.5) */
}

/* fmi2DoStep's communication point must be the FMU's time (FMI 2.0,
 * 4.2.2); a difference of rounding, relative 1e-9 of the time, is taken as
 * equal, since an importer adding steps of 0.01 s drifts by that much. */
Test(fmi_states, the_communication_point_is_the_fmus_time_up_to_rounding)
{
    fmi2Component c = instantiate();
    cr_assert_eq(fmu.fmi2SetupExperiment(c, fmi2False, 0, 1000, fmi2False, 0), fmi2OK, "%s", fh_last_log);
    cr_assert_eq(fmu.fmi2EnterInitializationMode(c), fmi2OK);
    cr_assert_eq(fmu.fmi2ExitInitializationMode(c), fmi2OK, "%s", fh_last_log);
    cr_expect_eq(fmu.fmi2DoStep(c, 1000 + 1e-9, 0.01, fmi2True), fmi2OK, "1e-12 relative: %s", fh_last_log);
    fmi2Real t = 0;
    cr_expect_eq(fmu.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t), fmi2OK);
    cr_expect_float_eq(t, 1000.01, 1e-9, "the FMU is at tc + h: %.17g", t);
    fh_last_log[0] = 0;
    cr_expect_eq(fmu.fmi2DoStep(c, 1000.01 + 1e-3, 0.01, fmi2True), fmi2Error, "1e-6 relative is another time");
    cr_expect(strstr(fh_last_log, "currentCommunicationPoint"), "%s", fh_last_log);
    fmu.fmi2FreeInstance(c);
}

/* Value references are 0 .. n - 1 for the n variables the model
 * description lists; one past them is refused, naming that range. */
Test(fmi_states, an_unknown_value_reference_is_refused_naming_the_range)
{
    cr_assert_gt(n_variables, 10u, "setup: %u variables", n_variables);
    char want[96];
    snprintf(want, sizeof want, "unknown value reference %u (this FMU has 0..%u)", n_variables,
             n_variables - 1);
    fmi2Component c = in_state(ST_STEP_COMPLETE);
    fmi2ValueReference vr = n_variables;
    fmi2Real x;
    fh_last_log[0] = 0;
    cr_expect_eq(fmu.fmi2GetReal(c, &vr, 1, &x), fmi2Error);
    cr_expect(strstr(fh_last_log, want), "want \"%s\", logged \"%s\"", want, fh_last_log);
    fmu.fmi2FreeInstance(c);
    c = in_state(ST_STEP_COMPLETE);
    vr = n_variables - 1;
    fmi2Integer k;
    fh_last_log[0] = 0;
    fmi2Status st = fmu.fmi2GetInteger(c, &vr, 1, &k);
    fmi2Real r;
    if (st != fmi2OK) /* the last variable is a Real */
        cr_expect_eq(fmu.fmi2GetReal(c, &vr, 1, &r), fmi2OK, "%s", fh_last_log);
    cr_expect(!strstr(fh_last_log, "unknown value reference"), "%s", fh_last_log);
    fmu.fmi2FreeInstance(c);
}
