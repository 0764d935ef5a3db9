/* A module's central pattern generator: one oscillator per actuator, the
 * phases coupled to the neighbours' through connector messages.
 *
 * The module keeps one reference phase phi (rad).  Actuator k follows
 *
 *   command_k = offset_k + amplitude_k * sin(phi + phase_k)
 *
 * with amplitude and offset clipped to the actuator's limits [lo, hi]
 * (an angle in position drive, a speed in velocity drive), so the command
 * never leaves them.  phi advances at the robot's shared frequency f,
 * detuned by the module's own clock error, and is pulled toward the
 * neighbours' reference phases (Kuramoto coupling with gain K):
 *
 *   dphi/dt = 2 pi f (1 + detune) + K / n * sum_j sin(phi_j - phi)
 *
 * over the n neighbours heard from during the last `window` seconds, whose
 * phase is extrapolated from the last word received at the nominal 2 pi f.
 * All reference phases lock together, so the actuators' phase differences
 * across modules converge to the differences of their learned phase_k: the
 * gait emerges from neighbour-to-neighbour messages.
 *
 * Messages: a PHASE word (type GL_MSG_PHASE, 24-bit payload phi / 2 pi *
 * 2^24) goes every `every` steps (default every step) on every connector
 * heard from within the window, and on all connectors in the module's
 * first step, so free connectors are
 * not flooded; the iteration clock's SYNC words (sent on all connectors)
 * take precedence in their step and refresh which links are alive. */
#ifndef GL_CPG_H
#define GL_CPG_H

#include "gl_iteration.h"

#define GL_MSG_PHASE 2
#define GL_CPG_PARAMS 3 /* per actuator: amplitude, offset, phase */
#define GL_CPG_MAX_PARAMS (GL_CPG_PARAMS * GL_MAX_ACTUATORS)

typedef enum { GL_CPG_AMPLITUDE = 0, GL_CPG_OFFSET = 1, GL_CPG_PHASE = 2 } gl_cpg_param;

typedef struct {
    uint8_t actuators;              /* 1..GL_MAX_ACTUATORS */
    uint8_t connectors;             /* 0..GL_MAX_CONNECTORS */
    gl_real frequency;              /* Hz, the same on every module */
    gl_real coupling;               /* K, rad/s */
    gl_real window;                 /* s a received phase stays usable */
    uint16_t every;                 /* PHASE words every this many steps, >= 1 */
    gl_real lo[GL_MAX_ACTUATORS];   /* command limits per actuator */
    gl_real hi[GL_MAX_ACTUATORS];
    gl_real off_lo[GL_MAX_ACTUATORS]; /* learned offsets range over [off_lo, off_hi] */
    gl_real off_hi[GL_MAX_ACTUATORS]; /* within [lo, hi] */
} gl_cpg_config;

/* The physical oscillator parameters of one actuator. */
typedef struct {
    gl_real amplitude, offset, phase;
} gl_oscillator;

typedef struct {
    gl_real phi;                              /* reference phase, [0, 2 pi) */
    gl_real detune;                           /* relative frequency error */
    gl_real heard_phi[GL_MAX_CONNECTORS];     /* last phase received */
    gl_real heard_at[GL_MAX_CONNECTORS];      /* when; < 0: never */
    gl_real last_heard[GL_MAX_CONNECTORS];    /* any word, for link liveness */
    uint32_t steps;                           /* steps whose words went out */
} gl_cpg;

int  gl_cpg_config_check(const gl_cpg_config *cfg, const char **field);
bool gl_cpg_config_equal(const gl_cpg_config *a, const gl_cpg_config *b);
/* Checks an oscillator's state (e.g. restored from a saved copy); 0, or -1
 * with the fault in *what. */
int  gl_cpg_state_check(const gl_cpg *c, const char **what);
void gl_cpg_init(gl_cpg *c, gl_real phi0, gl_real detune);
/* Words received this step at `now` (0 = none). */
void gl_cpg_receive(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, const int32_t *msg_in);
/* Advance phi from now to now + h. */
void gl_cpg_advance(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, gl_real h);
/* The word for connector `con` this step; `sync` is the iteration clock's
 * word (0 if none), which takes precedence. */
int32_t gl_cpg_message(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, unsigned con, int32_t sync);
/* Call once after all words of a step were taken. */
static inline void gl_cpg_sent(gl_cpg *c) { c->steps++; }

/* Amplitude >= 0 and offset clipped so that offset +- amplitude stays in
 * [lo, hi] of actuator k. */
gl_oscillator gl_cpg_clip(const gl_cpg_config *cfg, uint8_t k, gl_oscillator o);
/* Learned parameters are normalised to [0, 1] (gl_climb.h), three per
 * actuator at u[3k + gl_cpg_param]: amplitude = u_a (hi - lo) / 2, offset
 * = off_lo + u_o (off_hi - off_lo), phase = 2 pi u_p; the result is clipped
 * (so offset +- amplitude stays in [lo, hi]). */
gl_oscillator gl_cpg_oscillator(const gl_cpg_config *cfg, uint8_t k, const gl_real *u);
/* The inverse for a start vector (amplitude clipped first, offset into
 * [off_lo, off_hi]). */
void gl_cpg_normalise(const gl_cpg_config *cfg, uint8_t k, gl_oscillator o, gl_real *u);
/* Command of actuator k at the current phase, within [lo, hi]. */
gl_real gl_cpg_command(const gl_cpg *c, const gl_cpg_config *cfg, uint8_t k, gl_oscillator o);

/* Phase as a 24-bit word payload and back; wrap into [0, 2 pi). */
uint32_t gl_phase_encode(gl_real phi);
gl_real  gl_phase_decode(uint32_t payload);
gl_real  gl_wrap_phase(gl_real phi);
/* sin without libm (max error 2e-7 on any argument the wrap accepts). */
gl_real  gl_sin(gl_real x);

#endif
