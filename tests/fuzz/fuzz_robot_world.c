/* Fuzz target: a robot file all the way into the physics (issue 16): what
 * rb_model_load accepts is built as an ODE world with its module type's
 * default profile, settled, and stepped with every joint driven, so a
 * value that passes the checks but breaks ODE (a NaN rotation once did:
 * an assertion outside any step) is a finding, not only a parser crash. */
#include <stdint.h>
#include <stdlib.h>

#include "fz_file.h"
#include "module/mt_types.h"
#include "physics/ph_profile.h"
#include "physics/ph_world.h"
#include "robot/rb_model.h"

#define STEPS 20 /* 0.2 s of the ussr profile: contacts, motors, latches */

static void drive(ph_world *w, const rb_model *m)
{
    for (int i = 0; i < m->n_mod; i++)
        for (int k = 0; k < mt_get(m->mod[i].type)->n_joint; k++)
            ph_world_set_command(w, i, k, PH_MODE_VELOCITY, 3.0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rb_model *m = NULL;
    sh_err err;
    if (rb_model_load(fz_file(data, size, ".yaml"), &m, &err) != 0) {
        if (m || !err.msg[0])
            abort(); /* a failure must come with a message and no model */
        return 0;
    }
    ph_world *w = ph_world_create(m, ph_profile_default(m->mod[0].type), &err);
    if (w) {
        drive(w, m);
        /* An ODE error inside a step breaks the world and is reported (a
         * run ends as physics_failure): not a finding.  An abort or a
         * sanitiser report anywhere else is. */
        ph_world_step(w, STEPS);
        ph_world_destroy(w);
    } else if (!err.msg[0]) {
        abort();
    }
    rb_model_free(m);
    return 0;
}
