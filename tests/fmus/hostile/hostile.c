/* Hostile binaries for the host's tests (tests/python/fmu/test_hostile_binaries.py):
 * linked with the fault injector's own sources (from its FMU's sources/),
 * whose fmi2DoStep is renamed real_fmi2DoStep (objcopy), this file makes one of
 * two things a strict FMI layer never does.
 *
 *   -DRAW_STATUS=N   from t >= 10 s, fmi2DoStep returns N, which is no
 *                    fmi2Status (42, -1): the host must name the value.
 *   -DCTOR=crash     the binary's constructor writes through NULL, and
 *   -DCTOR=exit0     calls exit(0), both while the loader opens it: the
 *                    host's --check-fmu must not call such a binary ok. */
#include <stdlib.h>

#include "fmi2Functions.h"

fmi2Status real_fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior);

FMI2_Export fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior)
{
    fmi2Status st = real_fmi2DoStep(c, t, h, no_prior);
#ifdef RAW_STATUS
    if (t >= 10)
        return (fmi2Status)(RAW_STATUS);
#endif
    return st;
}

#define crash 1
#define exit0 2
#if defined(CTOR) && CTOR == crash
__attribute__((constructor)) static void hostile_load(void)
{
    volatile int *volatile nowhere = NULL;
    *nowhere = 1;
}
#elif defined(CTOR) && CTOR == exit0
__attribute__((constructor)) static void hostile_load(void) { exit(0); }
#endif
