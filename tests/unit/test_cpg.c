/* The CPG oscillator: sin without libm, phase words, coupling through
 * messages, and commands that never leave the actuator's limits. */
#include <criterion/criterion.h>
#include <math.h>

#include "gl_cpg.h"
#include "gl_rng.h"

static gl_cpg_config atron_limited(void)
{
    gl_cpg_config c = {.actuators = 1, .connectors = 8, .frequency = 1.0 / 7, .coupling = 1.0,
                       .window = 7.0, .every = 1, .lo = {-GL_PI / 3}, .hi = {GL_PI / 3},
                       .off_lo = {-GL_PI / 6}, .off_hi = {GL_PI / 6}}; /* the FMU's defaults, pose 0 */
    return c;
}

Test(cpg, sin_matches_libm_everywhere)
{
    double worst = 0;
    for (double x = -40; x <= 40; x += 0.001)
        worst = fmax(worst, fabs(gl_sin(x) - sin(x)));
    cr_assert_lt(worst, 2e-7, "max |gl_sin - sin| = %g", worst);
}

Test(cpg, phase_words_round_trip_to_24_bits)
{
    for (double phi = -7; phi < 14; phi += 0.37) {
        int32_t w = GL_MSG(GL_MSG_PHASE, gl_phase_encode(phi));
        cr_assert_eq(GL_MSG_TYPE(w), GL_MSG_PHASE);
        double back = gl_phase_decode((uint32_t)GL_MSG_PAYLOAD(w));
        double err = fabs(remainder(back - phi, 2 * GL_PI));
        cr_assert_lt(err, 2 * GL_PI / (1 << 24), "phi %g -> %g", phi, back);
    }
}

/* Two modules linked connector 0 to connector 0, stepped like the host:
 * inputs, advance, outputs; returns the output phase difference. */
static double run_pair(double seconds, double loss, gl_cpg *a, gl_cpg *b, const gl_cpg_config *cfg,
                       double psi_a, double psi_b)
{
    const double h = 0.05;
    int32_t to_a[GL_MAX_CONNECTORS] = {0}, to_b[GL_MAX_CONNECTORS] = {0};
    gl_rng rng;
    gl_rng_seed(&rng, 5, 0);
    for (double t = 0; t < seconds; t += h) {
        gl_cpg_receive(a, cfg, t, to_a);
        gl_cpg_receive(b, cfg, t, to_b);
        gl_cpg_advance(a, cfg, t, h);
        gl_cpg_advance(b, cfg, t, h);
        int32_t wa = gl_cpg_message(a, cfg, t + h, 0, 0), wb = gl_cpg_message(b, cfg, t + h, 0, 0);
        gl_cpg_sent(a);
        gl_cpg_sent(b);
        to_b[0] = gl_rng_unit(&rng) < loss ? 0 : wa;
        to_a[0] = gl_rng_unit(&rng) < loss ? 0 : wb;
    }
    return remainder((b->phi + psi_b) - (a->phi + psi_a), 2 * GL_PI);
}

Test(cpg, coupling_converges_to_the_set_phase_difference)
{
    gl_cpg_config cfg = atron_limited();
    const double want = GL_PI / 2; /* actuator phases: A 0, B pi/2 */
    for (double start = 0.3; start < 6.2; start += 1.1) {
        gl_cpg a, b;
        gl_cpg_init(&a, 0, 0.01);
        gl_cpg_init(&b, start, -0.01);
        double got = run_pair(60, 0, &a, &b, &cfg, 0, want);
        /* Steady-state lag of a detuned pair: 2 pi f (0.02) / K = 0.018 rad. */
        cr_assert_lt(fabs(got - want), 0.03, "start %g: difference %g, want %g", start, got, want);
    }
}

Test(cpg, coupling_survives_heavy_loss_and_fails_without_messages)
{
    gl_cpg_config cfg = atron_limited();
    gl_cpg a, b;
    gl_cpg_init(&a, 0, 0.01);
    gl_cpg_init(&b, 2.5, -0.01);
    cr_assert_lt(fabs(run_pair(120, 0.9, &a, &b, &cfg, 0, 1.0) - 1.0), 0.05);
    /* All messages lost: the 2 % clock difference drifts 0.018 rad/s. */
    gl_cpg_init(&a, 0, 0.01);
    gl_cpg_init(&b, 1.0, -0.01);
    double d0 = remainder(b.phi - a.phi, 2 * GL_PI);
    double d1 = run_pair(50, 1.0, &a, &b, &cfg, 0, 0);
    cr_assert_float_eq(d1 - d0, -2 * GL_PI / 7 * 0.02 * 50, 0.01, "drift %g", d1 - d0);
}

Test(cpg, phase_goes_only_to_connectors_heard_recently)
{
    gl_cpg_config cfg = atron_limited();
    gl_cpg c;
    gl_cpg_init(&c, 1, 0);
    for (unsigned k = 0; k < 8; k++)
        cr_assert_eq(GL_MSG_TYPE(gl_cpg_message(&c, &cfg, 0, k, 0)), GL_MSG_PHASE, "first step: all");
    gl_cpg_sent(&c);
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.05, 3, 0), 0, "nobody heard on 3");
    int32_t in[GL_MAX_CONNECTORS] = {0};
    in[3] = GL_MSG(GL_MSG_SYNC, 4);
    gl_cpg_receive(&c, &cfg, 0.1, in);
    cr_assert_eq(GL_MSG_TYPE(gl_cpg_message(&c, &cfg, 0.15, 3, 0)), GL_MSG_PHASE);
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.15, 2, 0), 0);
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.15, 2, GL_MSG(GL_MSG_SYNC, 5)), GL_MSG(GL_MSG_SYNC, 5),
                 "SYNC takes precedence, on every connector");
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.1 + 7.01, 3, 0), 0, "link silent for a window: stop");
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.15, 8, 0), 0, "beyond `connectors`");
    cfg.every = 3; /* steps 1, 2 silent, 3 sends */
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.15, 3, 0), 0);
    gl_cpg_sent(&c);
    cr_assert_eq(gl_cpg_message(&c, &cfg, 0.2, 3, 0), 0);
    gl_cpg_sent(&c);
    cr_assert_eq(GL_MSG_TYPE(gl_cpg_message(&c, &cfg, 0.25, 3, 0)), GL_MSG_PHASE);
}

Test(cpg, amplitude_and_offset_respect_the_joint_limits)
{
    gl_cpg_config cfg = atron_limited();
    cfg.actuators = 2;
    cfg.lo[1] = cfg.off_lo[1] = -1.047, cfg.hi[1] = cfg.off_hi[1] = 1.047; /* a speed limit, velocity drive */
    gl_rng rng;
    gl_rng_seed(&rng, 9, 1);
    gl_cpg c;
    gl_cpg_init(&c, 0, 0);
    for (int i = 0; i < 20000; i++) {
        uint8_t k = (uint8_t)(i & 1);
        gl_oscillator o = {4 * gl_rng_unit(&rng) - 1, 6 * gl_rng_unit(&rng) - 3, 7 * gl_rng_unit(&rng)};
        gl_oscillator cl = gl_cpg_clip(&cfg, k, o);
        cr_assert_geq(cl.amplitude, 0);
        cr_assert_geq(cl.offset - cl.amplitude, cfg.lo[k] - 1e-12);
        cr_assert_leq(cl.offset + cl.amplitude, cfg.hi[k] + 1e-12);
        c.phi = 7 * gl_rng_unit(&rng);
        double u = gl_cpg_command(&c, &cfg, k, o);
        cr_assert(u >= cfg.lo[k] && u <= cfg.hi[k], "command %g outside [%g, %g]", u, cfg.lo[k], cfg.hi[k]);
        gl_real norm[3 * GL_MAX_ACTUATORS] = {0};
        for (int p = 0; p < 3; p++)
            norm[3 * k + p] = gl_rng_unit(&rng);
        gl_oscillator m = gl_cpg_oscillator(&cfg, k, norm);
        cr_assert_leq(m.offset + m.amplitude, cfg.hi[k] + 1e-12);
        cr_assert_geq(m.offset - m.amplitude, cfg.lo[k] - 1e-12);
        cr_assert(m.offset >= cfg.off_lo[k] - 1e-12 && m.offset <= cfg.off_hi[k] + 1e-12,
                  "learned offset %g outside [%g, %g]", m.offset, cfg.off_lo[k], cfg.off_hi[k]);
    }
    /* Within the limits nothing is clipped, and normalising round-trips. */
    gl_oscillator o = {0.4, 0.3, 1.2}, back;
    gl_real u[3];
    gl_cpg_normalise(&cfg, 0, o, u);
    back = gl_cpg_oscillator(&cfg, 0, u);
    cr_assert_float_eq(back.amplitude, 0.4, 1e-12);
    cr_assert_float_eq(back.offset, 0.3, 1e-12);
    cr_assert_float_eq(back.phase, 1.2, 1e-12);
}

Test(cpg, bad_settings_are_named)
{
    gl_cpg_config cfg = atron_limited();
    const char *f;
    cr_assert_eq(gl_cpg_config_check(&cfg, &f), 0);
    cfg.frequency = 0;
    cr_assert_eq(gl_cpg_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "frequency");
    cfg = atron_limited();
    cfg.hi[0] = cfg.lo[0];
    cr_assert_eq(gl_cpg_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "limits");
    cfg = atron_limited();
    cfg.off_hi[0] = GL_PI / 2; /* offsets beyond the envelope */
    cr_assert_eq(gl_cpg_config_check(&cfg, &f), -1);
    cr_assert_str_eq(f, "offset_range");
}

/* A phase is in [0, 2 pi) (gl_cpg.h's state): a new oscillator's state,
 * its reference phase and every neighbour's at 0, passes the check, as
 * does a phase just under 2 pi or 0.5; 2 pi itself and below 0 do not. */
Test(cpg, state_check_takes_exactly_the_phases_in_0_to_2_pi)
{
    const char *what = NULL;
    gl_cpg c;
    gl_cpg_init(&c, 0, 0);
    cr_assert_eq(gl_cpg_state_check(&c, &what), 0, "a new oscillator's state: %s", what);
    const gl_real ok[] = {0, 0.5, 1, GL_PI, nextafter(GL_TWO_PI, 0)};
    const gl_real bad[] = {-1e-12, -0.5, GL_TWO_PI, 7};
    for (int which = 0; which < 2; which++) {
        for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
            gl_cpg_init(&c, 0, 0);
            *(which ? &c.heard_phi[3] : &c.phi) = ok[i];
            cr_expect_eq(gl_cpg_state_check(&c, &what), 0, "%s %.17g refused: %s",
                         which ? "a neighbour's phase" : "the phase", (double)ok[i], what);
        }
        for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            gl_cpg_init(&c, 0, 0);
            *(which ? &c.heard_phi[3] : &c.phi) = bad[i];
            cr_expect_eq(gl_cpg_state_check(&c, &what), -1, "%s %.17g taken",
                         which ? "a neighbour's phase" : "the phase", (double)bad[i]);
        }
    }
}
