/* ph_profile: the profile table. Numbers: ussr-models.md section 1 "ODE and
 * world settings" (ATRON) and section 2 "World" (M-TRAN); the USSR quirks:
 * section 7 and sim_host/README.md ("USSR as it ran"). */
#include "ph_profile.h"

#include <stddef.h>
#include <string.h>

/* What every ussr ATRON profile shares (dt, quickstep 15, damping 0.5). */
#define PH_ATRON_USSR                                                          \
    .dt = 0.01, .gravity = 9.82, .erp = 0.8, .cfm = 1e-4, .joint_cfm = 1e-4,  \
    .iterations = 15, .surface_layer = 0.001, .linear_damping = 0.5,          \
    .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .explode_speed = 20.0
/* What every ussr M-TRAN profile shares (dt 0.005; damping 0.5 but in one). */
#define PH_MTRAN_USSR_D(damping)                                               \
    .mtran = 1, .dt = 0.005, .gravity = 9.82, .erp = 0.8, .cfm = 1e-4, .iterations = 15,  \
    .surface_layer = 0.001, .linear_damping = (damping),                      \
    .mu_ground = {1.0, 1.0, 100.0}, .mu_module = 0.002, .explode_speed = 20.0
#define PH_MTRAN_USSR PH_MTRAN_USSR_D(0.5)
/* The USSR quirks: overshoot guard (15 N m ATRON, JMEATRONFactory.java:153;
 * 8 N m M-TRAN, its stop torque defaults to the motor's), bang-bang
 * set-points, odejava inertia, USSR M-TRAN masses, contacts per pair (USSR
 * 50, OdePhysicsSpace.java:344; ours 8). */
#define PH_QUIRKS(guard, bang, inertia, masses, contacts)                      \
    .guard_torque = {(guard) ? 15.0 : 0.0, (guard) ? 15.0 : 0.0,              \
                     (guard) ? 8.0 : 0.0},                                     \
    .bang_bang = (bang), .box_inertia = (inertia), .mtran_masses = (masses),  \
    .max_contacts = (contacts)

static const ph_profile ph_table[] = {
    /* ussr with a sweep-and-prune broad phase: the same contacts as the
     * hash space of ussr-legacy, found faster (sim_host/README.md, "Speed"). */
    {.name = "ussr", PH_ATRON_USSR, PH_QUIRKS(0, 0, 0, 0, 8), .space = PH_SPACE_SAP},
    /* ussr as it was before the speed work (hash space): the sweeps' speed
     * reference runs it. */
    {.name = "ussr-legacy", PH_ATRON_USSR, PH_QUIRKS(0, 0, 0, 0, 8)},
    /* ussr with 4 contacts per pair spread over the patch: 1.3x faster,
     * but robots at rest creep 3-5x more, so not the default (measured:
     * sim_host/README.md, "Speed"). */
    {.name = "ussr-contacts4", PH_ATRON_USSR, PH_QUIRKS(0, 0, 0, 0, 4),
     .contact_spread = 1, .space = PH_SPACE_SAP},
    /* USSR exactly: latches as fixed joints (for comparison; they drift). */
    {.name = "ussr-fixed", PH_ATRON_USSR, .fixed_joints = 1,
     PH_QUIRKS(0, 0, 0, 0, 8)},
    /* ussr with trimesh hemispheres, to measure the hull-vs-trimesh choice. */
    {.name = "ussr-trimesh", PH_ATRON_USSR, .dome_trimesh = 1,
     PH_QUIRKS(0, 0, 0, 0, 8)},
    /* One USSR quirk each, to measure it alone; then all of them. */
    {.name = "ussr+inertia", PH_ATRON_USSR, PH_QUIRKS(0, 0, 1, 0, 8)},
    {.name = "ussr+guard", PH_ATRON_USSR, PH_QUIRKS(1, 0, 0, 0, 8)},
    {.name = "ussr+bangbang", PH_ATRON_USSR, PH_QUIRKS(0, 1, 0, 0, 8)},
    {.name = "ussr+contacts50", PH_ATRON_USSR, PH_QUIRKS(0, 0, 0, 0, 50)},
    /* The quirks with a measured effect; 8 contacts per pair, not USSR's 50,
     * which change no measured velocity beyond its noise and cost 1.2-1.6x
     * (sim_host/README.md, "Contacts per pair"). Hash space: with SAP the
     * snake's travelling wave fell to 8x its holding drift ("Speed"). */
    {.name = "ussr-asran", PH_ATRON_USSR, PH_QUIRKS(1, 1, 1, 0, 8)},
    {.name = "ussr-asran+contacts50", PH_ATRON_USSR, PH_QUIRKS(1, 1, 1, 0, 50)},
    {.name = "ussr-asran-fixed", PH_ATRON_USSR, .fixed_joints = 1,
     PH_QUIRKS(1, 1, 1, 0, 8)},
    /* M-TRAN's light link between two motorised hinges makes quickstep's
     * 15 SOR iterations diverge from the constraints (a held joint yields
     * 10 deg, stops are passed); the exact solver is cheap at 8 modules.
     * The walker's ring is a closed loop of hinges whose set-points can
     * disagree: joint CFM 1e-3 softens it, so its LCP degenerates less
     * often (sim_host/README.md, "Closed loops"). */
    {.name = "ussr-mtran", PH_MTRAN_USSR, .joint_cfm = 1e-3, .exact_solver = 1,
     PH_QUIRKS(0, 0, 0, 0, 8)},
    /* ussr-mtran without USSR's velocity-halving damping, to measure what
     * the hack does to the M-TRAN robots (results/DISCUSSION.md, falls). */
    {.name = "ussr-mtran-undamped", PH_MTRAN_USSR_D(1.0),
     .joint_cfm = 1e-3, .exact_solver = 1, PH_QUIRKS(0, 0, 0, 0, 8)},
    {.name = "ussr-mtran+guard", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     .exact_solver = 1, PH_QUIRKS(1, 0, 0, 0, 8)},
    {.name = "ussr-mtran+bangbang", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     .exact_solver = 1, PH_QUIRKS(0, 1, 0, 0, 8)},
    {.name = "ussr-mtran+contacts50", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     .exact_solver = 1, PH_QUIRKS(0, 0, 0, 0, 50)},
    {.name = "ussr-mtran+masses", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     .exact_solver = 1, PH_QUIRKS(0, 0, 0, 1, 8)},
    {.name = "ussr-mtran+quickstep", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     PH_QUIRKS(0, 0, 0, 0, 8)},
    {.name = "ussr-mtran+masses+quickstep", PH_MTRAN_USSR, .joint_cfm = 1e-3,
     PH_QUIRKS(0, 0, 0, 1, 8)},
    /* Every quirk but the 50 contacts (as ussr-asran), and USSR's joint CFM
     * 1e-4: M-TRAN as USSR ran it. */
    {.name = "ussr-mtran-asran", PH_MTRAN_USSR, .joint_cfm = 1e-4,
     PH_QUIRKS(1, 1, 0, 1, 8)},
    {.name = "ussr-mtran-asran+contacts50", PH_MTRAN_USSR, .joint_cfm = 1e-4,
     PH_QUIRKS(1, 1, 0, 1, 50)},
    {.name = "realistic", .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-4, .iterations = 30,
     .surface_layer = 0.001, .linear_damping = 1.0,
     .mu_ground = {1.0, 1.0, 1.0}, .mu_module = 0.5, .explode_speed = 20.0,
     PH_QUIRKS(0, 0, 0, 0, 8)},
    {.name = "realistic-mtran", .mtran = 1, .dt = 0.005, .gravity = 9.82, .erp = 0.8,
     .cfm = 1e-4, .joint_cfm = 1e-3, .exact_solver = 1, .iterations = 30,
     .surface_layer = 0.001, .linear_damping = 1.0,
     .mu_ground = {1.0, 1.0, 1.0}, .mu_module = 0.5, .explode_speed = 20.0,
     PH_QUIRKS(0, 0, 0, 0, 8)},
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
    return "ussr, ussr-legacy, ussr-contacts4, ussr-fixed, ussr-trimesh, "
           "ussr+inertia, ussr+guard, "
           "ussr+bangbang, ussr+contacts50, ussr-asran, ussr-asran+contacts50, "
           "ussr-asran-fixed, "
           "ussr-mtran, ussr-mtran-undamped, ussr-mtran+guard, "
           "ussr-mtran+bangbang, ussr-mtran+contacts50, ussr-mtran+masses, "
           "ussr-mtran+quickstep, ussr-mtran+masses+quickstep, "
           "ussr-mtran-asran, ussr-mtran-asran+contacts50, realistic, realistic-mtran";
}

/* The paper's experiments run USSR as the authors ran it (measurements and
 * the reasons: sim_host/README.md, "USSR as it ran"). */
const ph_profile *ph_profile_default(mt_id type)
{
    return ph_profile_find(type == MT_MTRAN ? "ussr-mtran-asran" : "ussr-asran");
}

int ph_profile_fits(const ph_profile *p, mt_id type)
{
    return p->mtran == (type == MT_MTRAN);
}
