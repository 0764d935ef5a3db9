/* A minimal freestanding "module firmware" around the learner core.
 *
 * Linked with -nostdlib for a Cortex-M4 by `make embedded-size`, it proves
 * that the core needs no libc, no heap and no libm, and gives the linker a
 * real caller so that flash sizes count only code a module would run.  The
 * reward and the joint angle come from memory-mapped stand-ins here; on a
 * module they come from the radio and the encoder. */
#include "gl_atron_actions.h"
#include "gl_climb.h"
#include "gl_cpg.h"
#include "gl_gait_table.h"
#include "gl_iteration.h"
#include "gl_learner.h"

/* GCC may emit calls to memset and memcpy even with -ffreestanding (for
 * struct initialisation and copies); every firmware provides them. */
void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    while (n--)
        *d++ = (unsigned char)c;
    return dst;
}

void *memcpy(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n--)
        *d++ = *s++;
    return dst;
}

/* Sizes the report reads with nm (one object per measured type). */
gl_learner gl_size_learner;
gl_gait_table gl_size_gait_table;
gl_iteration gl_size_iteration;
gl_atron_rhythm gl_size_atron_rhythm;
gl_cpg gl_size_cpg;
gl_climb gl_size_climb;

volatile gl_real reward_register, angle_register;
volatile int32_t reward_count_register, connector_register[GL_MAX_CONNECTORS];
volatile gl_real command_register;

static void basic_module(void)
{
    static const gl_learner_config cfg = {GL_STRATEGY_PAPER, (gl_real)0.1, (gl_real)0.2, 3};
    static const gl_iteration_config icfg = {(gl_real)7.0, (gl_real)0.2};
    gl_iteration_init(&gl_size_iteration, 0);
    gl_learner_init(&gl_size_learner, &cfg, 1, 0);
    gl_atron_rhythm_init(&gl_size_atron_rhythm, angle_register);
    int32_t msgs[GL_MAX_CONNECTORS];
    for (uint32_t tick = 0; tick < 1000; tick++) {
        gl_real now = (gl_real)tick * (gl_real)0.01;
        for (int c = 0; c < GL_MAX_CONNECTORS; c++)
            msgs[c] = connector_register[c];
        gl_boundary b = gl_iteration_tick(&gl_size_iteration, &icfg, now, now + (gl_real)0.01,
                                          reward_count_register, msgs, GL_MAX_CONNECTORS);
        if (b == GL_BOUNDARY_REWARD)
            gl_learner_reward(&gl_size_learner, &cfg, reward_register);
        if (b != GL_BOUNDARY_NONE)
            gl_atron_rhythm_begin(&gl_size_atron_rhythm);
        gl_command c = gl_atron_command(&gl_size_atron_rhythm,
                                        (gl_atron_action)gl_learner_action(&gl_size_learner),
                                        angle_register,
                                        gl_iteration_phase(&gl_size_iteration, &icfg, now),
                                        (gl_real)1.047);
        command_register = c.target;
        connector_register[0] = gl_iteration_message(&gl_size_iteration);
    }
}

static void gait_table_module(void)
{
    static const gl_table_config cfg = {
        .learner = {GL_STRATEGY_PAPER, (gl_real)0.0333, (gl_real)0.04, 3},
        .actuators = 2,
        .rows = 5,
        .setpoint = {(gl_real)-0.5236, 0, (gl_real)0.5236},
    };
    gl_table_init(&gl_size_gait_table, &cfg, 1, 0);
    for (int32_t k = 1; k < 100; k++) {
        gl_table_reward(&gl_size_gait_table, &cfg, reward_register, k);
        command_register = gl_table_target(&gl_size_gait_table, &cfg, 1, (gl_real)0.5);
    }
}

/* An M-TRAN-like CPG module: two oscillators on one coupled phase, their six
 * parameters learned by hill climbing or SPSA (chosen by a register, so both
 * are linked), an evaluation of the incumbent every fifth iteration. */
static void cpg_module(void)
{
    static const gl_cpg_config cfg = {.actuators = 2, .connectors = 6, .frequency = (gl_real)0.667,
                                      .coupling = 2, .window = (gl_real)1.5, .every = 1,
                                      .lo = {(gl_real)-0.52, (gl_real)-0.52}, .hi = {(gl_real)0.52, (gl_real)0.52},
                                      .off_lo = {(gl_real)-0.26, (gl_real)-0.26},
                                      .off_hi = {(gl_real)0.26, (gl_real)0.26}};
    const gl_climb_config ccfg = {.method = (gl_climb_method)(reward_count_register & 1), .n = 6,
                                  .wrap_mask = 0x24, .sigma = (gl_real)0.05, .adapt = (gl_real)0.2,
                                  .step = (gl_real)0.02, .stability = 20, .calibrate = 3};
    static const gl_iteration_config icfg = {(gl_real)1.5, (gl_real)0.2};
    gl_real u0[GL_CLIMB_MAX] = {0};
    gl_iteration_init(&gl_size_iteration, 0);
    gl_cpg_init(&gl_size_cpg, 0, 0);
    gl_climb_init(&gl_size_climb, &ccfg, u0, 1, 0);
    int32_t msgs[GL_MAX_CONNECTORS];
    for (uint32_t tick = 0; tick < 1000; tick++) {
        gl_real now = (gl_real)tick * (gl_real)0.01;
        for (int c = 0; c < GL_MAX_CONNECTORS; c++)
            msgs[c] = connector_register[c];
        gl_boundary b = gl_iteration_tick(&gl_size_iteration, &icfg, now, now + (gl_real)0.01,
                                          reward_count_register, msgs, 6);
        if (b == GL_BOUNDARY_REWARD)
            gl_climb_reward(&gl_size_climb, &ccfg, reward_register);
        if (b != GL_BOUNDARY_NONE)
            gl_climb_next(&gl_size_climb, &ccfg, gl_size_iteration.iteration % 5 == 0);
        gl_cpg_receive(&gl_size_cpg, &cfg, now, msgs);
        gl_cpg_advance(&gl_size_cpg, &cfg, now, (gl_real)0.01);
        for (uint8_t k = 0; k < 2; k++)
            command_register = gl_cpg_command(&gl_size_cpg, &cfg, k,
                                              gl_cpg_oscillator(&cfg, k, gl_climb_params(&gl_size_climb)));
        int32_t sync = gl_iteration_message(&gl_size_iteration);
        for (unsigned c = 0; c < 6; c++)
            connector_register[c] = gl_cpg_message(&gl_size_cpg, &cfg, now, c, sync);
        gl_cpg_sent(&gl_size_cpg);
    }
}

void Reset_Handler(void)
{
    basic_module();
    gait_table_module();
    cpg_module();
    for (;;) {
    }
}
