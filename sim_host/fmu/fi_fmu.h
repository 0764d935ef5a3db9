/* fi_fmu: loading FMI 2.0 Co-Simulation FMUs into the host.
 *
 * An FMU archive is untrusted input until proven otherwise: before anything
 * is extracted, every entry is checked (no absolute path, no "..", no link,
 * device or pipe, bounded size, no duplicate), modelDescription.xml is read
 * with expat, the only shared object in binaries/linux64 must be
 * <modelIdentifier>.so, and its ELF dynamic symbols must define every fmi2*
 * function (fi_elf.h), all read from memory; an FMU this host cannot run
 * (canBeInstantiatedOnlyOncePerProcess, needsExecutionTool other than
 * PythonFMU's) is refused.  Only then is that binary extracted, into a
 * private temporary folder, and loaded, with the FMU's resources/ unpacked
 * beside it for its fmi2Instantiate (and libpython loaded first for a
 * PythonFMU binary).  An opened fi_fmu
 * is immutable; any number of instances may be made from it.  (The FMU's
 * code then runs in this process, as in every FMI importer; a GUID that
 * the binary does not know is refused by its fmi2Instantiate.) */
#ifndef FI_FMU_H
#define FI_FMU_H

#include <stddef.h>
#include <stdint.h>

#include "common/sh_err.h"
#include "fmi2Functions.h"

#define FI_MAX_ENTRIES 4096
#define FI_MAX_UNPACKED (256u << 20) /* bytes, all entries together */
#define FI_MAX_DESCRIPTION (16u << 20) /* bytes of modelDescription.xml */

typedef enum { FI_REAL = 'R', FI_INTEGER = 'I', FI_BOOLEAN = 'B', FI_STRING = 'S' } fi_type;

typedef struct {
    char *name;
    uint32_t vr;
    fi_type type;
    char causality[20]; /* as in the XML: parameter, input, output, ... */
} fi_var;

typedef struct fi_fmu fi_fmu;

fi_fmu *fi_fmu_open(const char *path, sh_err *err);
/* Every check of fi_fmu_open on an archive in memory, nothing extracted or
 * loaded: the description can be read, instances cannot be made; `label`
 * names it in messages. */
fi_fmu *fi_fmu_inspect_buffer(const void *data, size_t len, const char *label, sh_err *err);
/* Only the checks of a modelDescription.xml's text (for fuzzing and tools). */
fi_fmu *fi_fmu_from_description(const char *xml, size_t len, const char *label, sh_err *err);
void fi_fmu_close(fi_fmu *f);

const char *fi_fmu_path(const fi_fmu *f);
const char *fi_fmu_guid(const fi_fmu *f);
const char *fi_fmu_identifier(const fi_fmu *f);
/* What the FMU declares it drives, in <VendorAnnotations><Tool
 * name="gait-learning"><Module types="atron ..." actuators="1"/>: module
 * type names as in robot files ("" if undeclared) and the number of joints
 * per module (-1 if undeclared). */
#define FI_TOOL_NAME "gait-learning"
const char *fi_fmu_module_types(const fi_fmu *f);
int fi_fmu_actuators(const fi_fmu *f);
size_t fi_fmu_var_count(const fi_fmu *f);
const fi_var *fi_fmu_var_at(const fi_fmu *f, size_t i); /* NULL for i >= fi_fmu_var_count */
/* The variable `name` of the given type and causality; NULL with a message
 * naming the FMU, the variable and what was expected. */
const fi_var *fi_fmu_require(const fi_fmu *f, const char *name, fi_type type,
                             const char *causality, sh_err *err);

/* One instance.  Its log messages are kept: the last one explains a
 * failed call. */
typedef struct fi_inst fi_inst;

fi_inst *fi_inst_new(const fi_fmu *f, const char *name, sh_err *err);
void fi_inst_free(fi_inst *in);
const char *fi_inst_last_message(const fi_inst *in);
fmi2Component fi_inst_component(const fi_inst *in);
/* The FMU's function table, resolved once at open. */
typedef struct {
    fmi2GetTypesPlatformTYPE *GetTypesPlatform;
    fmi2GetVersionTYPE *GetVersion;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetStringTYPE *GetString;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives;
    fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep;
    fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetStringStatusTYPE *GetStringStatus;
} fi_api;

const fi_api *fi_fmu_api(const fi_fmu *f);

#endif
