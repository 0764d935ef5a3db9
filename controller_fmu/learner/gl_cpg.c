#include "gl_cpg.h"

#define PHASE_SCALE ((gl_real)16777216.0) /* 2^24 steps per revolution */

gl_real gl_wrap_phase(gl_real phi)
{
    /* Phases stay within a few revolutions of [0, 2 pi): a truncating
     * division is exact enough and needs no libm. */
    int32_t turns = (int32_t)(phi / GL_TWO_PI);
    phi -= (gl_real)turns * GL_TWO_PI;
    if (phi < 0)
        phi += GL_TWO_PI;
    return phi >= GL_TWO_PI ? phi - GL_TWO_PI : phi;
}

gl_real gl_sin(gl_real x)
{
    x = gl_wrap_phase(x);
    if (x > GL_PI)
        x -= GL_TWO_PI;              /* [-pi, pi] */
    if (x > GL_PI / 2)
        x = GL_PI - x;               /* sin(pi - x) = sin(x) */
    else if (x < -GL_PI / 2)
        x = -GL_PI - x;
    gl_real x2 = x * x;              /* Taylor to x^11 on [-pi/2, pi/2] */
    return x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42 * (1 - x2 / 72 * (1 - x2 / 110)))));
}

uint32_t gl_phase_encode(gl_real phi)
{
    uint32_t p = (uint32_t)(gl_wrap_phase(phi) / GL_TWO_PI * PHASE_SCALE + (gl_real)0.5);
    return p & GL_MSG_PAYLOAD_MASK;
}

gl_real gl_phase_decode(uint32_t payload)
{
    return (gl_real)(payload & GL_MSG_PAYLOAD_MASK) / PHASE_SCALE * GL_TWO_PI;
}

int gl_cpg_config_check(const gl_cpg_config *cfg, const char **field)
{
    *field = cfg->actuators < 1 || cfg->actuators > GL_MAX_ACTUATORS ? "actuators"
           : cfg->connectors > GL_MAX_CONNECTORS                    ? "connectors"
           : !(cfg->frequency > 0)                                  ? "frequency"
           : !(cfg->coupling >= 0)                                  ? "coupling"
           : !(cfg->window > 0)                                     ? "window"
           : cfg->every < 1                                         ? "phase_every"
                                                                    : NULL;
    for (uint8_t k = 0; !*field && k < cfg->actuators; k++)
        if (!(cfg->lo[k] < cfg->hi[k]))
            *field = "limits";
        else if (!(cfg->lo[k] <= cfg->off_lo[k] && cfg->off_lo[k] < cfg->off_hi[k] && cfg->off_hi[k] <= cfg->hi[k]))
            *field = "offset_range";
    return *field ? -1 : 0;
}

bool gl_cpg_config_equal(const gl_cpg_config *a, const gl_cpg_config *b)
{
    bool same = a->actuators == b->actuators && a->connectors == b->connectors &&
                a->frequency == b->frequency && a->coupling == b->coupling &&
                a->window == b->window && a->every == b->every;
    for (int k = 0; same && k < GL_MAX_ACTUATORS; k++)
        same = a->lo[k] == b->lo[k] && a->hi[k] == b->hi[k] && a->off_lo[k] == b->off_lo[k] &&
               a->off_hi[k] == b->off_hi[k];
    return same;
}

static bool is_phase(gl_real x)
{
    return x >= 0 && x < GL_TWO_PI;
}

int gl_cpg_state_check(const gl_cpg *c, const char **what)
{
    *what = !is_phase(c->phi)                            ? "cpg: reference phase outside [0, 2 pi)"
          : !(c->detune > -1 && c->detune < 1)           ? "cpg: clock error outside (-1, 1)"
                                                         : NULL;
    for (int i = 0; !*what && i < GL_MAX_CONNECTORS; i++)
        if (!is_phase(c->heard_phi[i]) || !gl_finite(c->heard_at[i]) || !gl_finite(c->last_heard[i]))
            *what = "cpg: a neighbour's phase or time is not a finite phase or time";
    return *what ? -1 : 0;
}

void gl_cpg_init(gl_cpg *c, gl_real phi0, gl_real detune)
{
    *c = (gl_cpg){.phi = gl_wrap_phase(phi0), .detune = detune};
    for (int i = 0; i < GL_MAX_CONNECTORS; i++)
        c->heard_at[i] = c->last_heard[i] = -1;
}

void gl_cpg_receive(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, const int32_t *msg_in)
{
    for (unsigned i = 0; i < cfg->connectors; i++) {
        if (!msg_in[i])
            continue;
        c->last_heard[i] = now;
        if (GL_MSG_TYPE(msg_in[i]) == GL_MSG_PHASE) {
            c->heard_phi[i] = gl_phase_decode((uint32_t)GL_MSG_PAYLOAD(msg_in[i]));
            c->heard_at[i] = now;
        }
    }
}

static bool fresh(gl_real at, const gl_cpg_config *cfg, gl_real now)
{
    return at >= 0 && now - at <= cfg->window;
}

void gl_cpg_advance(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, gl_real h)
{
    gl_real omega = GL_TWO_PI * cfg->frequency, pull = 0;
    unsigned n = 0;
    for (unsigned i = 0; i < cfg->connectors; i++)
        if (fresh(c->heard_at[i], cfg, now)) {
            gl_real phi_j = c->heard_phi[i] + omega * (now - c->heard_at[i]);
            pull += gl_sin(phi_j - c->phi);
            n++;
        }
    gl_real rate = omega * (1 + c->detune) + (n ? cfg->coupling * pull / (gl_real)n : 0);
    c->phi = gl_wrap_phase(c->phi + rate * h);
}

int32_t gl_cpg_message(gl_cpg *c, const gl_cpg_config *cfg, gl_real now, unsigned con, int32_t sync)
{
    if (con >= cfg->connectors)
        return 0;
    if (sync)
        return sync;
    if (c->steps == 0 || (c->steps % cfg->every == 0 && fresh(c->last_heard[con], cfg, now)))
        return GL_MSG(GL_MSG_PHASE, gl_phase_encode(c->phi));
    return 0;
}

gl_oscillator gl_cpg_clip(const gl_cpg_config *cfg, uint8_t k, gl_oscillator o)
{
    gl_real lo = cfg->lo[k], hi = cfg->hi[k];
    o.offset = o.offset < lo ? lo : (o.offset > hi ? hi : o.offset);
    gl_real room = o.offset - lo < hi - o.offset ? o.offset - lo : hi - o.offset;
    o.amplitude = o.amplitude < 0 ? 0 : (o.amplitude > room ? room : o.amplitude);
    return o;
}

gl_real gl_cpg_command(const gl_cpg *c, const gl_cpg_config *cfg, uint8_t k, gl_oscillator o)
{
    o = gl_cpg_clip(cfg, k, o);
    gl_real u = o.offset + o.amplitude * gl_sin(c->phi + o.phase);
    /* Rounding may leave u one ulp outside: the limits are hard. */
    return u < cfg->lo[k] ? cfg->lo[k] : (u > cfg->hi[k] ? cfg->hi[k] : u);
}

gl_oscillator gl_cpg_oscillator(const gl_cpg_config *cfg, uint8_t k, const gl_real *u)
{
    gl_real span = cfg->hi[k] - cfg->lo[k];
    const gl_real *p = u + GL_CPG_PARAMS * k;
    gl_oscillator o = {p[GL_CPG_AMPLITUDE] * span / 2,
                       cfg->off_lo[k] + p[GL_CPG_OFFSET] * (cfg->off_hi[k] - cfg->off_lo[k]),
                       p[GL_CPG_PHASE] * GL_TWO_PI};
    return gl_cpg_clip(cfg, k, o);
}

void gl_cpg_normalise(const gl_cpg_config *cfg, uint8_t k, gl_oscillator o, gl_real *u)
{
    gl_real olo = cfg->off_lo[k], ohi = cfg->off_hi[k];
    o.offset = o.offset < olo ? olo : (o.offset > ohi ? ohi : o.offset);
    o = gl_cpg_clip(cfg, k, o);
    gl_real span = cfg->hi[k] - cfg->lo[k];
    gl_real *p = u + GL_CPG_PARAMS * k;
    p[GL_CPG_AMPLITUDE] = 2 * o.amplitude / span;
    p[GL_CPG_OFFSET] = (o.offset - olo) / (ohi - olo);
    p[GL_CPG_PHASE] = gl_wrap_phase(o.phase) / GL_TWO_PI;
}
