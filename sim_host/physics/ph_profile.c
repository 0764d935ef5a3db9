/* ph_profile: the profile table. Numbers: ussr-models.md section 1 "ODE and
 * world settings" (ATRON) and section 2 "World" (M-TRAN). */
#include "ph_profile.h"

#include <stddef.h>
#include <string.h>

static const ph_profile ph_table[] = {
    /* A sweep-and-prune broad phase: the same contacts as the hash space
     * of ussr-legacy, found faster (sim_host/README.md, "Speed"). */
    {.name = "ussr", .dt = 0.01, .gravity = 9.82, .erp = 0.8, .cfm = 1e-4,
     .joint_cfm = 1e-4, .iterations = 15, .surface_layer = 0.001,
     .linear_damping = 0.5, .mu_ground = {1.0, 1.0, 100.0},
     .mu_module = 0.002, .max_contacts = 8, .space = PH_SPACE_SAP,
     .explode_speed = 20.0},
    /* ussr as it was before the speed work (hash space); make bench
     * compares the two, and the sweeps' speed reference runs it. */
    {.name = "ussr-legacy", .dt = 0.01, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 15,
     .surface_layer = 0.001, .linear_damping = 0.5,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 8,
     .explode_speed = 20.0},
    /* ussr with 4 contacts per pair spread over the patch: 1.3x faster,
     * but robots at rest creep 3-5x more, so not the default (measured:
     * sim_host/README.md, "Speed"). */
    {.name = "ussr-contacts4", .dt = 0.01, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 15,
     .surface_layer = 0.001, .linear_damping = 0.5,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 4,
     .contact_spread = 1, .space = PH_SPACE_SAP, .explode_speed = 20.0},
    /* USSR exactly: latches as fixed joints (for comparison; they drift). */
    {.name = "ussr-fixed", .dt = 0.01, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 15, .fixed_joints = 1,
     .surface_layer = 0.001, .linear_damping = 0.5,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 8,
     .explode_speed = 20.0},
    /* ussr with trimesh hemispheres, to measure the hull-vs-trimesh choice. */
    {.name = "ussr-trimesh", .dt = 0.01, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 15, .dome_trimesh = 1,
     .surface_layer = 0.001, .linear_damping = 0.5,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 8,
     .explode_speed = 20.0},
    /* M-TRAN's light link between two motorised hinges makes quickstep's
     * 15 SOR iterations diverge from the constraints (a held joint yields
     * 10 deg, stops are passed); the exact solver is cheap at 8 modules.
     * The walker's ring is a closed loop of hinges whose set-points can
     * disagree: joint CFM 1e-3 softens it, so its LCP degenerates less
     * often (sim_host/README.md, "Closed loops"). */
    {.name = "ussr-mtran", .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-3, .exact_solver = 1, .iterations = 15,
     .surface_layer = 0.001, .linear_damping = 0.5,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 8,
     .explode_speed = 20.0},
    /* ussr-mtran without USSR's velocity-halving damping, to measure what
     * the hack does to the M-TRAN robots (results/DISCUSSION.md, falls). */
    {.name = "ussr-mtran-undamped", .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-3, .exact_solver = 1, .iterations = 15,
     .surface_layer = 0.001, .linear_damping = 1.0,
     .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .max_contacts = 8,
     .explode_speed = 20.0},
    {.name = "realistic", .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 30,
     .surface_layer = 0.001, .linear_damping = 1.0,
     .mu_ground = {1.0, 1.0, 1.0}, .mu_module = 0.5, .max_contacts = 8,
     .explode_speed = 20.0},
    {.name = "realistic-mtran", .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-3, .exact_solver = 1, .iterations = 30,
     .surface_layer = 0.001, .linear_damping = 1.0,
     .mu_ground = {1.0, 1.0, 1.0}, .mu_module = 0.5, .max_contacts = 8,
     .explode_speed = 20.0},
};

const ph_profile *ph_profile_find(const char *name)
{
    for (size_t i = 0; i < sizeof ph_table / sizeof ph_table[0]; i++)
        if (strcmp(ph_table[i].name, name) == 0)
            return &ph_table[i];
    return NULL;
}

const char *ph_profile_names(void)
{
    return "ussr, ussr-legacy, ussr-contacts4, ussr-fixed, ussr-trimesh, ussr-mtran, ussr-mtran-undamped, "
           "realistic, realistic-mtran";
}

const ph_profile *ph_profile_default(mt_id type)
{
    return ph_profile_find(type == MT_MTRAN ? "ussr-mtran" : "ussr");
}
