/* Fuzz target: the robot-file reader and validator (rb_model_load: libyaml,
 * rb_parse, the geometry checks with libccd). */
#include <stdint.h>
#include <stdlib.h>

#include "fz_file.h"
#include "robot/rb_model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rb_model *m = NULL;
    sh_err err;
    if (rb_model_load(fz_file(data, size, ".yaml"), &m, &err) == 0)
        rb_model_free(m);
    else if (m || !err.msg[0])
        abort(); /* a failure must come with a message and no model */
    return 0;
}
