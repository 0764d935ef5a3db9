/* cs_resolve: the experiment and its physics as JSON. */
#include "cosim/cs_resolve.h"

#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "cosim/cs_experiment.h"
#include "module/mt_types.h"
#include "physics/ph_profile.h"
#include "robot/rb_model.h"

static json_t *per_type(const double v[MT_COUNT])
{
    json_t *o = json_object();
    for (int t = 0; t < MT_COUNT; t++)
        json_object_set_new(o, mt_get((mt_id)t)->name, json_real(v[t]));
    return o;
}

/* The profile under physics/profiles.yaml's field names and words. */
static json_t *profile_json(const ph_profile *p)
{
    static const char *space[] = {"hash", "sap", "simple", "spheres"};
    return json_pack("{s:s, s:s, s:f, s:f, s:f, s:f, s:f, s:s, s:i, s:s, s:s, s:f, s:f, s:o, s:f, "
                     "s:i, s:b, s:s, s:f, s:o, s:b, s:b, s:b}",
                     "name", p->name, "robots", p->mtran ? "mtran" : "atron", "dt", p->dt,
                     "gravity", p->gravity, "erp", p->erp, "cfm", p->cfm, "joint_cfm", p->joint_cfm,
                     "solver", p->exact_solver ? "exact" : "quickstep", "iterations", p->iterations,
                     "hemispheres", p->dome_trimesh ? "trimesh" : "hull",
                     "latches", p->fixed_joints ? "fixed" : "merged", "surface_layer", p->surface_layer,
                     "linear_damping", p->linear_damping, "mu_ground", per_type(p->mu_ground),
                     "mu_module", p->mu_module, "max_contacts", p->max_contacts,
                     "contact_spread", p->contact_spread, "space", space[p->space],
                     "explode_speed", p->explode_speed, "guard_torque", per_type(p->guard_torque),
                     "bang_bang", p->bang_bang, "box_inertia", p->box_inertia,
                     "mtran_masses", p->mtran_masses);
}

static json_t *links_json(const cs_links *l)
{
    return json_pack("{s:f, s:i, s:f, s:f}", "loss", l->loss, "delay_steps", l->delay_steps,
                     "baud", l->baud, "reward_loss", l->reward_loss);
}

static json_t *event_json(const cs_event *ev)
{
    static const char *kind[] = {"fault", "reactivate", "links", "connect", "disconnect",
                                 "reconfigure", "sequence"};
    json_t *o = json_pack("{s:i, s:s}", "iteration", ev->iteration, "kind", kind[ev->kind]);
    switch (ev->kind) {
    case CS_EV_FAULT:
        json_object_set_new(o, "angle_rad", json_real(ev->angle));
        /* fall through */
    case CS_EV_REACTIVATE:
        json_object_set_new(o, "module", json_string(ev->module));
        break;
    case CS_EV_CONNECT:
    case CS_EV_DISCONNECT:
        json_object_set_new(o, "module", json_string(ev->module));
        json_object_set_new(o, "connector", json_integer(ev->connector));
        break;
    case CS_EV_LINKS:
        json_object_set_new(o, "links", links_json(&ev->links));
        break;
    case CS_EV_RECONFIGURE:
        json_object_set_new(o, "robot", json_string(ev->robot));
        break;
    case CS_EV_SEQUENCE:
        json_object_set_new(o, "sequence", json_string(ev->sequence));
        break;
    }
    return o;
}

static json_t *experiment_json(const cs_experiment *e, const ph_profile *p)
{
    static const char *stop[] = {"false", "true", "authors"};
    json_t *params = json_object(), *events = json_array();
    for (int i = 0; i < e->n_params; i++)
        json_object_set_new(params, e->params[i].name, json_real(e->params[i].value));
    for (int i = 0; i < e->n_events; i++)
        json_array_append_new(events, event_json(&e->events[i]));
    return json_pack("{s:s, s:s, s:s, s:s, s:f, s:f, s:i, s:s, s:s, s:f, s:o, s:o, s:o}",
                     "name", e->name, "robot", e->robot, "fmu", e->fmu, "profile", p->name,
                     "period", e->period, "comm_step", e->comm_step, "iterations", e->iterations,
                     "reward_distance", e->horizontal_reward ? "horizontal" : "3d",
                     "stop_on_fall", stop[e->stop_on_fall], "poses_every", e->poses_every,
                     "links", links_json(&e->links), "controller", params, "events", events);
}

int cs_resolve_print(const char *experiment, const char *robot, FILE *out, sh_err *err)
{
    cs_experiment e;
    rb_model *m = NULL;
    if (cs_experiment_load(experiment, &e, err))
        return -1;
    if (robot) { /* as a run's --robot: the command line's path, as given */
        if (snprintf(e.robot, sizeof e.robot, "%s", robot) >= (int)sizeof e.robot)
            return sh_err_set(err, robot, 0, "path too long (fix: a shorter path)");
        e.robot_line = 0;
    }
    if (rb_model_load(e.robot, &m, err))
        return cs_experiment_blame(&e, e.robot_line, e.robot, "robot file", err);
    const ph_profile *p = ph_profile_choose(e.profile, m->mod[0].type, m->name, "profile", e.file,
                                            e.profile_line, err); /* as the run chooses it */
    rb_model_free(m);
    if (!p)
        return -1;
    json_t *doc = json_pack("{s:o, s:o}", "experiment", experiment_json(&e, p), "physics", profile_json(p));
    int bad = !doc || json_dumpf(doc, out, JSON_SORT_KEYS | JSON_INDENT(1) | JSON_REAL_PRECISION(15)) ||
              fputc('\n', out) == EOF || fflush(out);
    json_decref(doc);
    if (bad)
        return sh_err_set(err, "sim_host", 0, "cannot write the resolved experiment (fix: check the output "
                          "stream, e.g. free disk space)");
    return 0;
}
