/* Fuzz target: the experiment-file reader (cs_experiment_load). */
#include <stdint.h>
#include <stdlib.h>

#include "cosim/cs_experiment.h"
#include "fz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cs_experiment e;
    sh_err err = {{0}};
    if (cs_experiment_load(fz_file(data, size, ".yaml"), &e, &err) != 0 && !err.msg[0])
        abort();
    return 0;
}
