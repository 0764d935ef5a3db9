/* Cpg: a central pattern generator on one module, its parameters learned
 * from the shared reward by the module alone.
 *
 * Each actuator follows an oscillator (gl_cpg.h) whose amplitude, offset
 * and phase this module learns with hill climbing or SPSA (gl_climb.h);
 * the oscillators' reference phases are coupled to the neighbours' through
 * PHASE words on the connectors, and the iteration clock (gl_iteration.h)
 * delimits the trials of the learner.  Module-type defaults (drive, limits,
 * frequency) come from the FMU's config.h. */
#include "config.h"
#include "fmu_model.h"
#include "gl_actuator.h"
#include "gl_climb.h"
#include "gl_cpg.h"
#include "gl_iteration.h"
#include "model_common.h"

typedef struct {
    /* parameters */
    int32_t module_id, seed, strategy, connectors, actuators, drive, phase_every, eval_every, calibrate;
    double period, timeout, frequency, coupling, detune, link_window;
    double lower, upper, envelope, offset_range, amplitude_start, sigma, adapt, step, stability;
    double pose[GL_MAX_ACTUATORS];
    /* inputs */
    double reward;
    int32_t reward_count;
    int32_t msg_in[GL_MAX_CONNECTORS];
    /* outputs */
    int32_t iteration, kept, greedy;
    int32_t mode[GL_MAX_ACTUATORS];
    double command[GL_MAX_ACTUATORS];
    double phase;
    int32_t msg_out[GL_MAX_CONNECTORS];
    /* locals */
    double param[GL_MAX_ACTUATORS][GL_CPG_PARAMS];
    double record;
    /* state */
    gl_cpg_config cfg;
    gl_climb_config ccfg;
    gl_iteration_config icfg;
    gl_iteration clock;
    gl_cpg cpg;
    gl_climb climb;
} cpg_data;

#define OFF(f) offsetof(cpg_data, f)

/* Smallest accepted values of parameters that must be positive (FMI ranges
 * are closed): a slower oscillation than once a day, a smaller perturbation
 * or step than this, learn nothing in any trial. */
#define MIN_FREQUENCY 1e-5
#define MIN_SIGMA     1e-6
#define MIN_STEP      1e-6
#define MIN_LIMIT     1e-3 /* rad or rad/s: the smallest motion worth commanding */

static const double default_pose[GL_MAX_ACTUATORS] = {0};

static const char *const climb_items[] = {"hill", "spsa"};
static const char *const climb_item_descriptions[] = {
    "hill climbing: a perturbed candidate replaces the evaluated incumbent if its reward is higher",
    "SPSA: a two-sided gradient estimate per two iterations, Spall's gain sequences"};
static const fmu_enum climb_enum = {"CpgStrategy", climb_items, climb_item_descriptions, 2};

static const fmu_var_group groups[] = {
    PARAM_INT("module_id", OFF(module_id), 0, 0, 65535, "module number; selects this module's random streams"),
    PARAM_INT("seed", OFF(seed), 1, 0, 2147483647, "seed of the trial"),
    PARAM_ENUM("strategy", OFF(strategy), GL_CLIMB_HILL, &climb_enum, "how the parameters are learned"),
    PARAM_INT("connectors", OFF(connectors), DEFAULT_CONNECTORS, 0, GL_MAX_CONNECTORS,
              "connectors used for messages (msg_in[1..connectors], msg_out[1..connectors])"),
    PARAM_INT("actuators", OFF(actuators), DEFAULT_ACTUATORS, 1, GL_MAX_ACTUATORS,
              "actuators driven by this module, one oscillator each"),
    PARAM_ENUM("drive", OFF(drive), DEFAULT_DRIVE, &mode_enum,
               "how the oscillators drive the actuators (command and limits in rad/s or rad)"),
    PARAM_REAL("period", OFF(period), DEFAULT_PERIOD, MIN_PERIOD, 1e6, "s", "learning iteration T"),
    PARAM_REAL("reward_timeout", OFF(timeout), 0.2, 0, 10, NULL,
               "start the next iteration alone after T * (1 + this) without reward or SYNC"),
    PARAM_REAL("frequency", OFF(frequency), DEFAULT_FREQUENCY, MIN_FREQUENCY, 100, "Hz",
               "oscillator frequency, the same on every module of the robot"),
    PARAM_REAL("coupling", OFF(coupling), DEFAULT_COUPLING, 0, 1000, "rad/s",
               "phase coupling gain K toward the neighbours' reference phases"),
    PARAM_REAL("detune", OFF(detune), 0.01, 0, 0.5, NULL,
               "bound of this module's clock error: its frequency is f (1 + U(-detune, detune))"),
    PARAM_INT("phase_every", OFF(phase_every), 1, 1, 1000,
              "communication steps between PHASE words (1 = every step)"),
    PARAM_REAL("link_window", OFF(link_window), DEFAULT_PERIOD, MIN_PERIOD, 1e6, "s",
                    "a link heard within this time gets PHASE words; a received phase is used this long"),
    /* Limits hold 0 (the home angle, standstill), so no pair of them is empty. */
    PARAM_REAL("lower", OFF(lower), DEFAULT_LOWER, -100, -MIN_LIMIT, NULL,
               "lower limit of every command (rad, or rad/s in velocity drive)"),
    PARAM_REAL("upper", OFF(upper), DEFAULT_UPPER, MIN_LIMIT, 100, NULL,
               "upper limit of every command (rad, or rad/s in velocity drive)"),
    PARAM_REAL("envelope", OFF(envelope), DEFAULT_ENVELOPE, MIN_LIMIT, 200, NULL,
               "commands stay within the centre (the pose in position drive, mid-limits in "
               "velocity drive) +- this, and within the limits (rad, or rad/s)"),
    PARAM_REAL("offset_range", OFF(offset_range), DEFAULT_OFFSET_RANGE, 0.01, 1, NULL,
               "learned offsets stay within the centre +- this fraction of the envelope"),
    PARAM_REAL("amplitude_start", OFF(amplitude_start), 0.3, 0, 1, NULL,
               "start amplitude as a fraction of half the envelope's span"),
    PARAM_REAL("sigma", OFF(sigma), 0.05, MIN_SIGMA, 0.5, NULL,
               "hill: first step; SPSA: first perturbation c (normalised units: a parameter spans 1)"),
    PARAM_REAL("adapt", OFF(adapt), 0.2, 0, 1, NULL,
               "hill climbing: 1/5 success rule rate (step x e^adapt on a success, "
               "e^(-adapt/4) on a failure; 0 = constant step)"),
    PARAM_REAL("step", OFF(step), 0.02, MIN_STEP, 0.5, NULL,
               "SPSA: wanted size of the first steps, sets the gain a from the first estimates"),
    PARAM_REAL("stability", OFF(stability), 20, 0, 1e6, NULL,
               "SPSA: Spall's A in a_k = a / (k + 1 + A)^0.602"),
    PARAM_INT("calibrate", OFF(calibrate), 3, 1, 100,
              "SPSA: gradient estimates at the start vector that choose the gain a"),
    PARAM_INT("eval_every", OFF(eval_every), 5, 0, 1000000,
              "iterations k with k % eval_every == 0 play the incumbent (greedy evaluation, its "
              "reward re-measures it); 0 = only until it is measured once"),
    PARAM_REALS("pose", OFF(pose), default_pose, -GL_PI, GL_PI, "rad",
                "initial pose of actuator [k]: its start offset in position drive", GL_MAX_ACTUATORS),
    INPUT_REWARD(OFF(reward)),
    INPUT_REWARD_COUNT(OFF(reward_count)),
    INPUT_MSG("msg_in", OFF(msg_in)),
    OUTPUT_INT("iteration", OFF(iteration), 0, INT32_MAX, "current learning iteration (from 0)", 0),
    OUTPUT_INT("kept", OFF(kept), -1, 1,
               "last decision: hill 1 kept / 0 dropped; SPSA 1 if R+ > R-; -1 none yet", 0),
    OUTPUT_INT("greedy", OFF(greedy), 0, 1,
               "1 while this iteration plays the incumbent (an evaluation), 0 while it explores", 0),
    OUTPUT_ENUM("mode", OFF(mode), &mode_enum,
                "mode of actuator [k]: the drive for used actuators, velocity (with command 0) "
                "for unused ones", GL_MAX_ACTUATORS),
    OUTPUT_REAL("command", OFF(command), NULL,
                "target of actuator [k] (rad/s or rad, by drive; 0 if unused)", GL_MAX_ACTUATORS),
    OUTPUT_REAL("phase", OFF(phase), "rad", "reference phase of the module's oscillators", 0),
    OUTPUT_MSG("msg_out", OFF(msg_out)),
    LOCAL_REAL("param", OFF(param), NULL,
               "oscillator [actuator, p] played: p = 1 amplitude, 2 offset (rad or rad/s), 3 phase (rad)",
               GL_MAX_ACTUATORS, GL_CPG_PARAMS),
    LOCAL_REAL("record", OFF(record), "m/s", "reward estimate of the incumbent (mean of its evaluations)", 0),
};

static void configs(const cpg_data *d, gl_cpg_config *c, gl_climb_config *cc)
{
    *c = (gl_cpg_config){.actuators = (uint8_t)d->actuators, .connectors = (uint8_t)d->connectors,
                         .frequency = (gl_real)d->frequency, .coupling = (gl_real)d->coupling,
                         .window = (gl_real)d->link_window,
                         .every = (uint16_t)d->phase_every};
    for (int k = 0; k < GL_MAX_ACTUATORS; k++) {
        /* the pose, inside the limits (a pose outside them is the limit's) */
        gl_real lower = (gl_real)d->lower, upper = (gl_real)d->upper, pose = (gl_real)d->pose[k];
        pose = pose < lower ? lower : (pose > upper ? upper : pose);
        gl_real centre = d->drive ? pose : (lower + upper) / 2, e = (gl_real)d->envelope;
        gl_real r = (gl_real)d->offset_range * e;
        gl_real lo = centre - e, hi = centre + e, olo = centre - r, ohi = centre + r;
        c->lo[k] = lo > lower ? lo : lower;
        c->hi[k] = hi < upper ? hi : upper;
        c->off_lo[k] = olo > c->lo[k] ? olo : c->lo[k];
        c->off_hi[k] = ohi < c->hi[k] ? ohi : c->hi[k];
    }
    uint16_t wrap = 0;
    for (int k = 0; k < d->actuators; k++)
        wrap |= (uint16_t)(1u << (GL_CPG_PARAMS * k + GL_CPG_PHASE));
    *cc = (gl_climb_config){.method = (gl_climb_method)d->strategy,
                            .n = (uint8_t)(GL_CPG_PARAMS * d->actuators), .wrap_mask = wrap,
                            .sigma = (gl_real)d->sigma, .adapt = (gl_real)d->adapt,
                            .step = (gl_real)d->step, .stability = (gl_real)d->stability,
                            .calibrate = (uint8_t)d->calibrate};
}

static int check(const void *p, char *msg, size_t len)
{
    gl_cpg_config c;
    gl_climb_config cc;
    configs(p, &c, &cc);
    const char *field;
    if (gl_cpg_config_check(&c, &field) == 0 && gl_climb_config_check(&cc, &field) == 0)
        return 0;
    /* Unreachable through the declared ranges; kept so that a model can
     * never start with settings the core would reject. */
    snprintf(msg, len, "parameter %s is out of range (see controller_fmu/README.md)", field);
    return -1;
}

static int validate(const void *p, char *msg, size_t len)
{
    const cpg_data *d = p;
    gl_cpg_config c;
    gl_climb_config cc;
    configs(d, &c, &cc);
    gl_iteration_config icfg = {(gl_real)d->period, (gl_real)d->timeout};
    const char *what = NULL;
    if (!gl_cpg_config_equal(&d->cfg, &c) || !gl_climb_config_equal(&d->ccfg, &cc) ||
        !gl_iteration_config_equal(&d->icfg, &icfg))
        what = "the CPG settings differ from the parameters";
    else if (gl_cpg_state_check(&d->cpg, &what) == 0 && gl_climb_state_check(&d->climb, &cc, &what) == 0 &&
             gl_iteration_state_check(&d->clock, &what) == 0)
        return 0;
    snprintf(msg, len, "%s", what);
    return -1;
}

static void publish(cpg_data *d, double now, bool stepped)
{
    const gl_real *u = gl_climb_params(&d->climb);
    for (int k = 0; k < GL_MAX_ACTUATORS; k++) {
        bool used = k < d->actuators;
        gl_oscillator o = used ? gl_cpg_oscillator(&d->cfg, (uint8_t)k, u) : (gl_oscillator){0, 0, 0};
        d->mode[k] = used && d->drive ? GL_MODE_POSITION : GL_MODE_VELOCITY;
        d->command[k] = used ? gl_cpg_command(&d->cpg, &d->cfg, (uint8_t)k, o) : 0;
        d->param[k][GL_CPG_AMPLITUDE] = o.amplitude;
        d->param[k][GL_CPG_OFFSET] = o.offset;
        d->param[k][GL_CPG_PHASE] = o.phase;
    }
    d->phase = d->cpg.phi;
    d->kept = d->climb.kept;
    d->greedy = d->climb.play == GL_PLAY_INCUMBENT;
    d->record = d->climb.record;
    d->iteration = d->clock.iteration;
    int32_t sync = gl_iteration_message(&d->clock);
    for (unsigned c = 0; c < GL_MAX_CONNECTORS; c++)
        d->msg_out[c] = gl_cpg_message(&d->cpg, &d->cfg, (gl_real)now, c, sync);
    /* The host reads messages only after a step: the first step's words,
     * sent on every connector, introduce the module to its neighbours. */
    if (stepped)
        gl_cpg_sent(&d->cpg);
}

static void setup(void *p, double start_time)
{
    cpg_data *d = p;
    configs(d, &d->cfg, &d->ccfg);
    d->icfg = (gl_iteration_config){(gl_real)d->period, (gl_real)d->timeout};
    gl_iteration_init(&d->clock, (gl_real)start_time);
    /* Stream 0 starts the oscillator (phase, clock error); stream 1 learns. */
    gl_rng start;
    gl_rng_seed(&start, (uint32_t)d->seed, 2u * (uint32_t)d->module_id);
    gl_real phi0 = GL_TWO_PI * gl_rng_unit(&start);
    gl_real detune = (gl_real)d->detune * (2 * gl_rng_unit(&start) - 1);
    gl_cpg_init(&d->cpg, phi0, detune);
    gl_real u0[GL_CLIMB_MAX] = {0};
    for (int k = 0; k < d->actuators; k++) {
        gl_real centre = (d->cfg.off_lo[k] + d->cfg.off_hi[k]) / 2;
        gl_oscillator o = {(gl_real)d->amplitude_start * (d->cfg.hi[k] - d->cfg.lo[k]) / 2,
                           d->drive ? (gl_real)d->pose[k] : centre, GL_TWO_PI * gl_rng_unit(&start)};
        gl_cpg_normalise(&d->cfg, (uint8_t)k, o, u0);
    }
    gl_climb_init(&d->climb, &d->ccfg, u0, (uint32_t)d->seed, 2u * (uint32_t)d->module_id + 1);
    publish(d, start_time, false);
}

static int step(void *p, double time, double h, char *msg, size_t len)
{
    (void)msg, (void)len;
    cpg_data *d = p;
    gl_boundary b = gl_iteration_tick(&d->clock, &d->icfg, (gl_real)time, (gl_real)(time + h),
                                      d->reward_count, d->msg_in, (unsigned)d->connectors);
    if (b == GL_BOUNDARY_REWARD)
        gl_climb_reward(&d->climb, &d->ccfg, (gl_real)d->reward);
    if (b != GL_BOUNDARY_NONE) /* every module evaluates in the same iterations */
        gl_climb_next(&d->climb, &d->ccfg, d->eval_every && d->clock.iteration % d->eval_every == 0);
    gl_cpg_receive(&d->cpg, &d->cfg, (gl_real)time, d->msg_in);
    gl_cpg_advance(&d->cpg, &d->cfg, (gl_real)time, (gl_real)h);
    publish(d, time + h, true);
    return 0;
}

CONFIGURED_MODEL(cpg_data);
