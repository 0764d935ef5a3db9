/* fmu_lifecycle: the FMU life cycle, many times over, for LeakSanitizer.
 *
 *   fmu_lifecycle CYCLES F.fmu...
 *
 * Each cycle on each FMU, through the host's real loader (fi_fmu):
 * instantiate, set up and initialise, step, get the state, step, set it
 * back, serialise it and restore the copy, free both states, terminate and
 * free the instance.  Built with ASan (make test-leaks), the process exits
 * non-zero if anything of it leaked; a call that fails is an error too. */
#include <stdio.h>
#include <stdlib.h>

#include "fmu/fi_fmu.h"

static int ok(fmi2Status st, const char *fmu, const char *call, int cycle)
{
    if (st == fmi2OK)
        return 1;
    fprintf(stderr, "fmu_lifecycle: %s: %s returned %d in cycle %d\n", fmu, call, (int)st, cycle);
    return 0;
}

static int cycle(const fi_fmu *f, int k, sh_err *err)
{
    const fi_api *a = fi_fmu_api(f);
    const char *p = fi_fmu_path(f);
    fi_inst *in = fi_inst_new(f, "leak-check", err);
    if (!in)
        return 0;
    fmi2Component c = fi_inst_component(in);
    fmi2FMUstate s = NULL, copy = NULL;
    size_t n = 0;
    char *bytes = NULL;
    int good = ok(a->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), p, "SetupExperiment", k) &&
               ok(a->EnterInitializationMode(c), p, "EnterInitializationMode", k) &&
               ok(a->ExitInitializationMode(c), p, "ExitInitializationMode", k) &&
               ok(a->DoStep(c, 0, 0.05, fmi2True), p, "DoStep", k) &&
               ok(a->GetFMUstate(c, &s), p, "GetFMUstate", k) &&
               ok(a->DoStep(c, 0.05, 0.05, fmi2True), p, "DoStep", k) &&
               ok(a->SetFMUstate(c, s), p, "SetFMUstate", k) &&
               ok(a->SerializedFMUstateSize(c, s, &n), p, "SerializedFMUstateSize", k) &&
               (bytes = malloc(n)) &&
               ok(a->SerializeFMUstate(c, s, (fmi2Byte *)bytes, n), p, "SerializeFMUstate", k) &&
               ok(a->DeSerializeFMUstate(c, (fmi2Byte *)bytes, n, &copy), p, "DeSerializeFMUstate", k) &&
               ok(a->SetFMUstate(c, copy), p, "SetFMUstate", k) &&
               ok(a->DoStep(c, 0.05, 0.05, fmi2True), p, "DoStep", k);
    good = ok(a->FreeFMUstate(c, &s), p, "FreeFMUstate", k) && good;
    good = ok(a->FreeFMUstate(c, &copy), p, "FreeFMUstate", k) && good;
    good = ok(a->Terminate(c), p, "Terminate", k) && good;
    free(bytes);
    fi_inst_free(in);
    return good;
}

int main(int argc, char **argv)
{
    int cycles = argc > 2 ? atoi(argv[1]) : 0;
    if (cycles < 1) {
        fputs("usage: fmu_lifecycle CYCLES F.fmu...\n", stderr);
        return 2;
    }
    for (int i = 2; i < argc; i++) {
        sh_err err = {{0}};
        fi_fmu *f = fi_fmu_open(argv[i], &err);
        for (int k = 0; f && k < cycles; k++)
            if (!cycle(f, k, &err)) {
                fprintf(stderr, "fmu_lifecycle: %s\n", err.msg[0] ? err.msg : "a call failed");
                fi_fmu_close(f);
                return 1;
            }
        if (!f) {
            fprintf(stderr, "fmu_lifecycle: %s\n", err.msg);
            return 1;
        }
        fi_fmu_close(f);
        printf("fmu_lifecycle: %s: %d cycles\n", argv[i], cycles);
    }
    return 0;
}
