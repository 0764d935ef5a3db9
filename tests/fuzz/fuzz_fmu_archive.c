/* Fuzz target: every check of an FMU archive before anything is extracted
 * or loaded (libzip, entry checks, the description, the binary's ELF
 * exports), on an archive in memory. */
#include <stdint.h>
#include <stdlib.h>

#include "fmu/fi_fmu.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sh_err err = {{0}};
    fi_fmu *f = fi_fmu_inspect_buffer(data, size, "fuzz.fmu", &err);
    if (f)
        fi_fmu_close(f);
    else if (!err.msg[0])
        abort();
    return 0;
}
