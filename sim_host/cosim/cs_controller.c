/* cs_controller: binding a controller FMU instance to a module. */
#include "cosim/cs_controller.h"

#include "cosim/cs_watchdog.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Every call into the FMU runs under the watchdog (cs_watchdog.h): the
 * comma sequences enter before the call, and left() runs after it. */
static fmi2Status left(fmi2Status s)
{
    cs_watchdog_leave();
    return s;
}
#define GUARD(c, what, call) (cs_watchdog_enter(what, (c)->name, (c)->module), left(call))

/* fmi2Status values are ordered by severity. */
static fmi2Status worst(fmi2Status a, fmi2Status b)
{
    return a > b ? a : b;
}

static int vr_of(const fi_fmu *f, const char *name, fi_type type, const char *causality,
                 fmi2ValueReference *vr, sh_err *err)
{
    const fi_var *v = fi_fmu_require(f, name, type, causality, err);
    if (!v)
        return -1;
    *vr = v->vr;
    return 0;
}

static const fi_var *find(const fi_fmu *f, const char *name)
{
    for (size_t i = 0; i < fi_fmu_var_count(f); i++)
        if (strcmp(fi_fmu_var_at(f, i)->name, name) == 0)
            return fi_fmu_var_at(f, i);
    return NULL;
}

static int fail_call(cs_controller *c, const fi_fmu *f, const char *what, sh_err *err)
{
    return sh_err_set(err, fi_fmu_path(f), 0, "%s failed: %s", what,
                      fi_inst_last_message(c->inst)[0] ? fi_inst_last_message(c->inst)
                                                       : "(no message)");
}

static int set_int(cs_controller *c, const fi_fmu *f, const char *name, long value, sh_err *err)
{
    fmi2ValueReference vr;
    if (vr_of(f, name, FI_INTEGER, "parameter", &vr, err))
        return -1;
    fmi2Integer v = (fmi2Integer)value;
    if (GUARD(c, "fmi2SetInteger", c->api->SetInteger(c->c, &vr, 1, &v)) != fmi2OK)
        return fail_call(c, f, name, err);
    return 0;
}

static int set_real(cs_controller *c, const fi_fmu *f, const char *name, double value, sh_err *err)
{
    fmi2ValueReference vr;
    if (vr_of(f, name, FI_REAL, "parameter", &vr, err))
        return -1;
    if (GUARD(c, "fmi2SetReal", c->api->SetReal(c->c, &vr, 1, &value)) != fmi2OK)
        return fail_call(c, f, name, err);
    return 0;
}

/* The experiment's controller parameters, by name, with the FMU's type. */
static int set_experiment_params(cs_controller *c, const fi_fmu *f, const cs_experiment *e,
                                 sh_err *err)
{
    for (int i = 0; i < e->n_params; i++) {
        const cs_param *p = &e->params[i];
        const fi_var *v = find(f, p->name);
        if (!v || strcmp(v->causality, "parameter") != 0)
            return sh_err_set(err, e->file, p->line, "controller parameter %s is not a parameter of %s "
                              "(fix: see controller_fmu/README.md for its variables)", p->name,
                              fi_fmu_path(f));
        /* Integers only when whole and in range: a cast would be undefined. */
        bool whole = p->value == floor(p->value) && fabs(p->value) <= 2147483647.0;
        fmi2Integer k = whole ? (fmi2Integer)p->value : 0;
        fmi2Status st =
            v->type == FI_REAL ? GUARD(c, "fmi2SetReal", c->api->SetReal(c->c, &v->vr, 1, &p->value))
            : v->type == FI_INTEGER && whole
                ? GUARD(c, "fmi2SetInteger", c->api->SetInteger(c->c, &v->vr, 1, &k))
                : fmi2Error;
        if (st != fmi2OK)
            return sh_err_set(err, e->file, p->line, "controller parameter %s = %g is refused by %s: %s "
                              "(fix: use a value the FMU allows)",
                              p->name, p->value, fi_fmu_path(f),
                              v->type == FI_INTEGER && !whole ? "it must be a 32-bit whole number"
                              : v->type != FI_REAL && v->type != FI_INTEGER
                                  ? "it is not a number parameter"
                                  : fi_inst_last_message(c->inst));
    }
    return 0;
}

static int bind_signals(cs_controller *c, const fi_fmu *f, sh_err *err)
{
    char name[32];
    if (vr_of(f, "reward", FI_REAL, "input", &c->vr_reward, err) ||
        vr_of(f, "reward_count", FI_INTEGER, "input", &c->vr_reward_count, err) ||
        vr_of(f, "iteration", FI_INTEGER, "output", &c->vr_iteration, err))
        return -1;
    for (int k = 0; k < CS_MAX_CONNECTORS; k++) {
        snprintf(name, sizeof name, "msg_in[%d]", k + 1);
        if (vr_of(f, name, FI_INTEGER, "input", &c->vr_msg_in[k], err))
            return -1;
        snprintf(name, sizeof name, "msg_out[%d]", k + 1);
        if (vr_of(f, name, FI_INTEGER, "output", &c->vr_msg_out[k], err))
            return -1;
    }
    if (c->reads_angle)
        return vr_of(f, "angle", FI_REAL, "input", &c->vr_angle, err) ||
               vr_of(f, "mode", FI_INTEGER, "output", &c->vr_mode[0], err) ||
               vr_of(f, "command", FI_REAL, "output", &c->vr_command[0], err);
    for (int k = 0; k < c->n_act; k++) {
        snprintf(name, sizeof name, "mode[%d]", k + 1);
        if (vr_of(f, name, FI_INTEGER, "output", &c->vr_mode[k], err))
            return -1;
        snprintf(name, sizeof name, "command[%d]", k + 1);
        if (vr_of(f, name, FI_REAL, "output", &c->vr_command[k], err))
            return -1;
    }
    return 0;
}

static int get_param_int(cs_controller *c, const fi_fmu *f, const char *name, int *out, sh_err *err)
{
    fmi2ValueReference vr;
    fmi2Integer v;
    if (vr_of(f, name, FI_INTEGER, "parameter", &vr, err))
        return -1;
    if (GUARD(c, "fmi2GetInteger", c->api->GetInteger(c->c, &vr, 1, &v)) != fmi2OK)
        return fail_call(c, f, name, err);
    *out = v;
    return 0;
}

/* The CPG family (no `rows`): its last keep/revert decision as the one
 * choice; the oscillator parameters played and the reference phase as q. */
static int bind_cpg_state(cs_controller *c, const fi_fmu *f, sh_err *err)
{
    char name[40];
    c->n_choice = 1;
    c->n_q = 0;
    if (vr_of(f, "kept", FI_INTEGER, "output", &c->vr_choice[0], err))
        return -1;
    for (int k = 0; k < c->n_act; k++)
        for (int p = 0; p < 3; p++) {
            snprintf(name, sizeof name, "param[%d,%d]", k + 1, p + 1);
            if (vr_of(f, name, FI_REAL, "local", &c->vr_q[c->n_q++], err))
                return -1;
        }
    return vr_of(f, "phase", FI_REAL, "output", &c->vr_q[c->n_q++], err);
}

/* What goes into the LEARNER log: the action and Q (basic), the used
 * entries and their estimates (gait tables), or the CPG's parameters. */
static int bind_state(cs_controller *c, const fi_fmu *f, sh_err *err)
{
    char name[40];
    if (c->reads_angle) {
        c->n_choice = 1;
        c->n_q = 3;
        if (vr_of(f, "action", FI_INTEGER, "output", &c->vr_choice[0], err))
            return -1;
        for (int a = 0; a < 3; a++) {
            snprintf(name, sizeof name, "q[%d]", a + 1);
            if (vr_of(f, name, FI_REAL, "local", &c->vr_q[a], err))
                return -1;
        }
        return 0;
    }
    if (!find(f, "rows"))
        return bind_cpg_state(c, f, err);
    int rows, sets;
    if (get_param_int(c, f, "rows", &rows, err) || get_param_int(c, f, "setpoints", &sets, err))
        return -1;
    c->n_choice = c->n_q = 0;
    for (int r = 0; r < rows; r++)
        for (int k = 0; k < c->n_act; k++) {
            snprintf(name, sizeof name, "entry[%d,%d]", r + 1, k + 1);
            if (c->n_choice == CS_MAX_CHOICES ||
                vr_of(f, name, FI_INTEGER, "output", &c->vr_choice[c->n_choice++], err))
                return -1;
            for (int s = 0; s < sets; s++) {
                snprintf(name, sizeof name, "q[%d,%d,%d]", r + 1, k + 1, s + 1);
                if (c->n_q == CS_MAX_Q || vr_of(f, name, FI_REAL, "local", &c->vr_q[c->n_q++], err))
                    return -1;
            }
        }
    return 0;
}

static int set_identity(cs_controller *c, const fi_fmu *f, const cs_controller_setup *s, sh_err *err)
{
    const cs_experiment *e = s->exp;
    if (set_int(c, f, "module_id", s->module_id, err) ||
        set_int(c, f, "seed", (long)(s->seed & 0x7fffffff), err) ||
        set_int(c, f, "connectors", s->n_conn, err) || set_real(c, f, "period", e->period, err))
        return -1;
    if (find(f, "team_seed") && set_int(c, f, "team_seed", (long)(s->seed & 0x7fffffff), err))
        return -1;
    if (c->reads_angle)
        return 0;
    char name[24];
    if (set_int(c, f, "actuators", c->n_act, err))
        return -1;
    for (int k = 0; k < c->n_act; k++) {
        snprintf(name, sizeof name, "pose[%d]", k + 1);
        if (set_real(c, f, name, s->pose[k], err))
            return -1;
    }
    return 0;
}

/* An FMU that declares what it drives (fi_fmu_module_types) must drive
 * this module's type and its number of joints; one that declares nothing
 * is taken on trust. */
static int check_module_type(const fi_fmu *f, const char *name, const cs_controller_setup *s,
                             sh_err *err)
{
    const char *types = fi_fmu_module_types(f);
    if (!types[0] || !s->type_name)
        return 0;
    size_t n = strlen(s->type_name);
    bool listed = false;
    for (const char *p = types; *p && !listed; p += strcspn(p, " ")) {
        p += strspn(p, " ");
        listed = strncmp(p, s->type_name, n) == 0 && (p[n] == ' ' || p[n] == 0);
    }
    if (listed && fi_fmu_actuators(f) == s->n_joint)
        return 0;
    return sh_err_set(err, s->robot_file ? s->robot_file : fi_fmu_path(f), s->robot_line,
                      "module %s is of type %s with %d joint(s), but %s drives module type %s "
                      "with %d joint(s) (fix: use the controller FMU for %s, see "
                      "controller_fmu/README.md, or another robot)",
                      name, s->type_name, s->n_joint, fi_fmu_path(f), types, fi_fmu_actuators(f),
                      s->type_name);
}

int cs_controller_open(cs_controller *c, const fi_fmu *f, const char *name,
                       const cs_controller_setup *s, sh_err *err)
{
    if (check_module_type(f, name, s, err))
        return -1;
    *c = (cs_controller){.api = fi_fmu_api(f), .n_conn = s->n_conn, .iteration = -1,
                         .module = s->module_id};
    snprintf(c->name, sizeof c->name, "%s", name);
    c->reads_angle = find(f, "angle") != NULL;
    c->n_act = c->reads_angle ? 1 : s->n_joint;
    if (!c->reads_angle && !find(f, "actuators"))
        return sh_err_set(err, fi_fmu_path(f), 0, "neither an `angle` input nor an `actuators` "
                          "parameter: not a controller FMU of this project");
    if (c->n_act > CS_MAX_JOINTS || s->n_conn > CS_MAX_CONNECTORS)
        return sh_err_set(err, fi_fmu_path(f), 0, "module has more joints or connectors than the "
                          "controller interface carries");
    cs_watchdog_enter("fmi2Instantiate", c->name, c->module);
    c->inst = fi_inst_new(f, name, err);
    cs_watchdog_leave();
    if (!c->inst)
        return -1;
    c->c = fi_inst_component(c->inst);
    if (GUARD(c, "fmi2SetupExperiment",
              c->api->SetupExperiment(c->c, fmi2False, 0, 0, fmi2False, 0)) != fmi2OK ||
        GUARD(c, "fmi2EnterInitializationMode", c->api->EnterInitializationMode(c->c)) != fmi2OK)
        return fail_call(c, f, "initialisation", err);
    if (set_identity(c, f, s, err) || set_experiment_params(c, f, s->exp, err) ||
        bind_signals(c, f, err))
        return -1;
    if (GUARD(c, "fmi2ExitInitializationMode", c->api->ExitInitializationMode(c->c)) != fmi2OK)
        return fail_call(c, f, "fmi2ExitInitializationMode", err);
    return bind_state(c, f, err);
}

void cs_controller_close(cs_controller *c)
{
    cs_watchdog_enter("fmi2FreeInstance", c->name, c->module);
    fi_inst_free(c->inst);
    cs_watchdog_leave();
    c->inst = NULL;
}

fmi2Status cs_controller_inputs(cs_controller *c, const int32_t *reward_iteration,
                                const double *reward, double angle, const int32_t *messages)
{
    fmi2Status s = fmi2OK;
    if (reward_iteration) {
        fmi2Integer count = *reward_iteration + 1; /* the FMUs count rewards from 1 */
        s = worst(s, GUARD(c, "fmi2SetReal", c->api->SetReal(c->c, &c->vr_reward, 1, reward)));
        s = worst(s, GUARD(c, "fmi2SetInteger",
                           c->api->SetInteger(c->c, &c->vr_reward_count, 1, &count)));
    }
    if (c->reads_angle)
        s = worst(s, GUARD(c, "fmi2SetReal", c->api->SetReal(c->c, &c->vr_angle, 1, &angle)));
    s = worst(s, GUARD(c, "fmi2SetInteger",
                       c->api->SetInteger(c->c, c->vr_msg_in, CS_MAX_CONNECTORS, messages)));
    return s;
}

fmi2Status cs_controller_step(cs_controller *c, double t, double h)
{
    return GUARD(c, "fmi2DoStep", c->api->DoStep(c->c, t, h, fmi2True));
}

fmi2Status cs_controller_outputs(cs_controller *c, fmi2Integer *mode, fmi2Real *command,
                                 fmi2Integer *msg_out)
{
    fmi2Integer it;
    size_t n = (size_t)c->n_act;
    fmi2Status s = GUARD(c, "fmi2GetInteger", c->api->GetInteger(c->c, c->vr_mode, n, mode));
    s = worst(s, GUARD(c, "fmi2GetReal", c->api->GetReal(c->c, c->vr_command, n, command)));
    s = worst(s, GUARD(c, "fmi2GetInteger",
                       c->api->GetInteger(c->c, c->vr_msg_out, CS_MAX_CONNECTORS, msg_out)));
    s = worst(s, GUARD(c, "fmi2GetInteger", c->api->GetInteger(c->c, &c->vr_iteration, 1, &it)));
    c->iteration = it;
    return s;
}

fmi2Status cs_controller_state(cs_controller *c, int16_t *choices, double *q)
{
    fmi2Integer ch[CS_MAX_CHOICES];
    fmi2Status s = GUARD(c, "fmi2GetInteger",
                         c->api->GetInteger(c->c, c->vr_choice, (size_t)c->n_choice, ch));
    s = worst(s, GUARD(c, "fmi2GetReal", c->api->GetReal(c->c, c->vr_q, (size_t)c->n_q, q)));
    for (int i = 0; i < c->n_choice; i++)
        choices[i] = (int16_t)ch[i];
    return s;
}

int cs_controllers_open(cs_controller **out, const fi_fmu *f, const rb_model *m,
                        const cs_experiment *e, uint64_t seed, sh_err *err)
{
    if (!(*out = calloc((size_t)m->n_mod, sizeof **out)))
        return sh_err_set(err, "sim_host", 0, "out of memory");
    for (int i = 0; i < m->n_mod; i++) {
        const rb_module *md = &m->mod[i];
        const mt_type *t = mt_get(md->type);
        cs_controller_setup s = {i, seed, t->n_conn, t->n_joint, md->pose, e,
                                 t->name, m->file, md->line};
        if (cs_controller_open(&(*out)[i], f, md->name, &s, err))
            return -1; /* the message names the file at fault; modules share parameters */
    }
    return 0;
}

void cs_controllers_close(cs_controller *ctl, int n)
{
    for (int i = 0; ctl && i < n; i++)
        if (ctl[i].inst)
            cs_controller_close(&ctl[i]);
    free(ctl);
}
