/* One loader of a built controller FMU for the C tests that drive its
 * binary as an importer would (test_fmi.c, test_fmi_states.c,
 * fmu_state_corpus.c): dlopen of build/stage/<id>/binaries/linux64/<id>.so,
 * every FMI 2.0 Co-Simulation function by name, the GUID and the value
 * references from the FMU's modelDescription.xml, and a logger that keeps
 * the last message.  Failures are Criterion assertions. */
#ifndef FMU_HARNESS_H
#define FMU_HARNESS_H

#include <stddef.h>

#include "fmi2Functions.h"

/* Every function of the Co-Simulation interface (FMI 2.0.5, section 4). */
#define FH_FUNCTIONS(X)                                                                              \
    X(fmi2GetTypesPlatform) X(fmi2GetVersion) X(fmi2SetDebugLogging) X(fmi2Instantiate)              \
    X(fmi2FreeInstance) X(fmi2SetupExperiment) X(fmi2EnterInitializationMode)                        \
    X(fmi2ExitInitializationMode) X(fmi2Terminate) X(fmi2Reset) X(fmi2GetReal) X(fmi2GetInteger)     \
    X(fmi2GetBoolean) X(fmi2GetString) X(fmi2SetReal) X(fmi2SetInteger) X(fmi2SetBoolean)            \
    X(fmi2SetString) X(fmi2GetFMUstate) X(fmi2SetFMUstate) X(fmi2FreeFMUstate)                       \
    X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate)                \
    X(fmi2GetDirectionalDerivative) X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives)   \
    X(fmi2DoStep) X(fmi2CancelStep) X(fmi2GetStatus) X(fmi2GetRealStatus) X(fmi2GetIntegerStatus)    \
    X(fmi2GetBooleanStatus) X(fmi2GetStringStatus)

#define FH_FIELD(name) name##TYPE *name;
typedef struct {
    void *so;
    char guid[64];
    char *xml; /* modelDescription.xml, NUL-terminated */
    FH_FUNCTIONS(FH_FIELD)
} fh_fmu;
#undef FH_FIELD

extern const char *const fh_function_names[];
extern const size_t fh_n_functions;

/* The last message an instance logged, and the callbacks that keep it. */
extern char fh_last_log[1024];
extern const fmi2CallbackFunctions fh_callbacks;

/* Loads FMU `id` (a shipped or a test FMU, as staged by `make fmus`):
 * asserts that the binary opens and exports every function above. */
void fh_load(fh_fmu *f, const char *id);
void fh_unload(fh_fmu *f);

/* The value reference of a variable by its name in modelDescription.xml;
 * fh_find_vr returns 0 when there is none, fh_vr asserts. */
int fh_find_vr(const fh_fmu *f, const char *name, fmi2ValueReference *vr);
fmi2ValueReference fh_vr(const fh_fmu *f, const char *name);
/* How many ScalarVariables the description declares. */
unsigned fh_variable_count(const fh_fmu *f);

#endif
