/* mt_types: constant module tables. Sources: ussr-models.md sections 1 (ATRON)
 * and 2 (M-TRAN III), docs/references.md; deviations are in sim_host/README.md. */
#include "module/mt_types.h"

#include <string.h>

#include "common/sh_math.h"

/* ATRON connector coordinate u (USSR ATRON connector positions
 * (+-u, +-u, -+sqrt(2) u)), giving a 0.0566 m radius, 45 deg off the equator. */
#define AU 0.0282843
#define AS 0.0400000 /* sqrt(2) * AU */
#define AN 0.5       /* AU / 0.0566 */
#define AZ 0.7071068 /* AS / 0.0566 */

/* Hemisphere: 0.4 kg; inertia of half a solid sphere about the sphere centre
 * (2/5 m r^2 about every axis) with the mesh's equator radius 0.0577 m. The
 * body origin is the module centre as in USSR, so both halves share it. */
#define A_MASS 0.4
#define A_I (0.4 * 0.4 * 0.0577 * 0.0577)
#define A_DOME 0.0577, 0.042, 0.0
/* USSR: setMass(0.4f) on odejava's default box (JMEATRONFactory.java:60-61,
 * org/odejava/Body.java:182, 320-327): 0.4/6 kg m^2, ~125x A_I. */
#define A_UI (0.4 / 6.0)

#define ATRON_BODY                                                            \
    .lattice = 0.08, .n_part = 2, .n_joint = 1, .n_conn = 8,                  \
    .part = {                                                                 \
        {.mass = A_MASS, .inertia = {A_I, A_I, A_I}, .ussr_mass = A_MASS,     \
         .ussr_inertia = {A_UI, A_UI, A_UI}, .n_shape = 1,                    \
         .shape = {{MT_SHAPE_DOME_NORTH, {0, 0, 0}, {A_DOME}}}},              \
        {.mass = A_MASS, .inertia = {A_I, A_I, A_I}, .ussr_mass = A_MASS,     \
         .ussr_inertia = {A_UI, A_UI, A_UI}, .n_shape = 1,                    \
         .shape = {{MT_SHAPE_DOME_SOUTH, {0, 0, 0}, {A_DOME}}}},              \
    },                                                                        \
    .conn = {                                                                 \
        {0, {AU, AU, -AS}, {AN, AN, -AZ}, 1},                                 \
        {0, {-AU, AU, -AS}, {-AN, AN, -AZ}, 0},                               \
        {0, {-AU, -AU, -AS}, {-AN, -AN, -AZ}, 1},                             \
        {0, {AU, -AU, -AS}, {AN, -AN, -AZ}, 0},                               \
        {1, {AU, AU, AS}, {AN, AN, AZ}, 1},                                   \
        {1, {-AU, AU, AS}, {-AN, AN, AZ}, 0},                                 \
        {1, {-AU, -AU, AS}, {-AN, -AN, AZ}, 1},                               \
        {1, {AU, -AU, AS}, {AN, -AN, AZ}, 0},                                 \
    }

/* Centre hinge: 6.28/6 rad/s ("6 seconds for one rotation"), 3 N m (DJC
 * "realistic" variant). Position gain: USSR Kp 50 per revolution of error
 * times maxVel = 50 * 1.0467 / (2 pi) = 8.33 /s; brake band 0.001 rev. */
#define ATRON_JOINT(lim, l, h)                                                \
    {.parent = 0, .child = 1, .anchor = {0, 0, 0}, .axis = {0, 0, 1},         \
     .limited = lim, .lo = l, .hi = h, .max_vel = 6.28 / 6.0,                 \
     .max_torque = 3.0, .kp = 8.33, .brake_band = 0.00628}

/* M-TRAN III block: 0.2 kg each (USSR sets the south block to 0.05 kg by a
 * bug; we use 0.2). Link: 0.02 kg so the module weighs 0.42 kg like the real
 * M-TRAN III (USSR never sets it). Inertia of a 6.5 cm cube / thin box. */
#define M_BM 0.2
#define M_BI (0.2 * 0.065 * 0.065 / 6.0)
#define M_LM 0.02
#define M_LX (0.02 * 0.065 * 0.065 / 6.0)
#define M_LY M_LX
/* USSR (JMEMTRANFactory.java:63-65): north 0.2 kg, south setMass(0.2f) then
 * setMass(0.05f), both on odejava's box (I = m/6); the link never set: ODE's
 * default body, 1 kg, 1 kg m^2. */
#define M_UN 0.2
#define M_US 0.05
#define M_CYL {MT_SHAPE_CYLINDER, {0, 0, 0}, {0.99 * 0.0325, 0.99 * 0.0325, 0}}
/* Hinges: 6.28/4 rad/s (90 deg/s), 8 N m, +-90 deg. USSR Kp 10 per half
 * revolution of error times maxVel = 10 * 1.57 / pi = 5 /s. */
#define MTRAN_JOINT(p, c, x)                                                  \
    {.parent = p, .child = c, .anchor = {x, 0, 0}, .axis = {0, 1, 0},         \
     .limited = 1, .lo = -SH_PI / 2, .hi = SH_PI / 2, .max_vel = 6.28 / 4.0,  \
     .max_torque = 8.0, .kp = 5.0, .brake_band = 0.00314}

static const mt_type mt_table[MT_COUNT] = {
    [MT_ATRON] = {.name = "atron", ATRON_BODY,
                  .joint = {ATRON_JOINT(0, 0.0, 0.0)}},
    [MT_ATRON_LIMITED] = {.name = "atron-limited", ATRON_BODY,
                          .joint = {ATRON_JOINT(1, -SH_PI / 2, SH_PI / 2)}},
    [MT_MTRAN] = {
        .name = "mtran", .lattice = 0.07, .n_part = 3, .n_joint = 2,
        .n_conn = 6,
        .part = {
            {.pos = {-0.0375, 0, 0}, .mass = M_BM, .inertia = {M_BI, M_BI, M_BI},
             .ussr_mass = M_UN, .ussr_inertia = {M_UN / 6, M_UN / 6, M_UN / 6},
             .n_shape = 2,
             .shape = {M_CYL, {MT_SHAPE_BOX, {-0.01625, 0, 0},
                               {0.01625, 0.0325, 0.0325}}}},
            {.pos = {0, 0, 0}, .mass = M_LM, .inertia = {M_LX, M_LY, M_LY},
             .ussr_mass = 1.0, .ussr_inertia = {1.0, 1.0, 1.0}, .n_shape = 1,
             .shape = {{MT_SHAPE_BOX, {0, 0, 0}, {0.0325, 0.008125, 0.008125}}}},
            {.pos = {0.0375, 0, 0}, .mass = M_BM, .inertia = {M_BI, M_BI, M_BI},
             .ussr_mass = M_US, .ussr_inertia = {M_US / 6, M_US / 6, M_US / 6},
             .n_shape = 2,
             .shape = {M_CYL, {MT_SHAPE_BOX, {0.01625, 0, 0},
                               {0.01625, 0.0325, 0.0325}}}},
        },
        /* USSR attaches both hinges the same way, centre then block, about
         * local y (JMEMTRANFactory.java:146,154-161), and Module.reset turns
         * each axis to -y in the centre's frame (JMERotationalActuator.java
         * reset, called by Module.assignToModulePosition): each angle is its
         * block relative to the link about +y. Pose offsets (-x, +x) so bend
         * the two blocks mirror-symmetrically, and the walker stands on its
         * feet (robots::mtran_robots_rest_on_their_fig1_parts). */
        .joint = {MTRAN_JOINT(1, 0, -0.0375), MTRAN_JOINT(1, 2, 0.0375)},
        .conn = {
            {0, {-0.07, 0, 0}, {-1, 0, 0}, 1},
            {0, {-0.0375, 0.0325, 0}, {0, 1, 0}, 1},
            {0, {-0.0375, -0.0325, 0}, {0, -1, 0}, 1},
            {2, {0.07, 0, 0}, {1, 0, 0}, 0},
            {2, {0.0375, 0.0325, 0}, {0, 1, 0}, 0},
            {2, {0.0375, -0.0325, 0}, {0, -1, 0}, 0},
        }},
};

const mt_type *mt_get(mt_id id)
{
    return &mt_table[id];
}

int mt_find(const char *name)
{
    for (int i = 0; i < MT_COUNT; i++)
        if (strcmp(mt_table[i].name, name) == 0)
            return i;
    return -1;
}

const char *mt_names(void)
{
    return "atron, atron-limited, mtran";
}
