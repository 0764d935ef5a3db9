/* Fuzz target: modelDescription.xml reading (expat and the checks of
 * fi_fmu), without an archive around it. */
#include <stdint.h>
#include <stdlib.h>

#include "fmu/fi_fmu.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sh_err err = {{0}};
    fi_fmu *f = fi_fmu_from_description((const char *)data, size, "fuzz.fmu", &err);
    if (f)
        fi_fmu_close(f);
    else if (!err.msg[0])
        abort();
    return 0;
}
