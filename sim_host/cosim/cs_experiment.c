/* cs_experiment: the experiment-file reader. */
#include "cosim/cs_experiment.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/sh_yaml.h"
#include "cosim/cs_path.h"

void cs_experiment_defaults(cs_experiment *e)
{
    *e = (cs_experiment){
        .period = 7.0,
        .comm_step = 0.05,
        .iterations = 20,
        .horizontal_reward = 1,
        .poses_every = 0.5,
        .links = {.baud = 19200},
    };
}

static int in_range(sh_yaml *y, yaml_node_t *n, const char *what, double v, double lo, double hi,
                    sh_err *err)
{
    if (v >= lo && v <= hi)
        return 0;
    return sh_err_set(err, y->file, sh_yaml_line(n), "%s = %g is out of range (fix: use a value in "
                      "[%g, %g])", what, v, lo, hi);
}

static int num_field(sh_yaml *y, yaml_node_t *map, const char *key, double lo, double hi,
                     double *out, sh_err *err)
{
    yaml_node_t *n = sh_yaml_get(y, map, key);
    if (!n)
        return 0;
    double v;
    if (sh_yaml_num(y, n, key, &v, err) || in_range(y, n, key, v, lo, hi, err))
        return -1;
    *out = v;
    return 0;
}

static int int_field(sh_yaml *y, yaml_node_t *map, const char *key, int lo, int hi, int *out,
                     sh_err *err)
{
    double v = *out;
    if (num_field(y, map, key, lo, hi, &v, err))
        return -1;
    if (v != floor(v))
        return sh_err_set(err, y->file, sh_yaml_line(sh_yaml_get(y, map, key)), "%s = %g must "
                          "be a whole number (fix: drop the fraction)", key, v);
    *out = (int)v;
    return 0;
}

static int str_field(sh_yaml *y, yaml_node_t *map, const char *key, char *out, size_t len,
                     sh_err *err)
{
    yaml_node_t *n = sh_yaml_get(y, map, key);
    const char *s;
    if (!n)
        return 0;
    if (sh_yaml_str(y, n, key, &s, err))
        return -1;
    if (!*s) /* profile: "" would silently mean the default */
        return sh_err_set(err, y->file, sh_yaml_line(n), "%s is empty (fix: give a value, or "
                          "leave the key out for the default)", key);
    if (strlen(s) >= len)
        return sh_err_set(err, y->file, sh_yaml_line(n), "%s is longer than %zu characters (fix: "
                          "shorten it)", key, len - 1);
    strcpy(out, s);
    return 0;
}

/* A path key: resolved against the experiment file's folder. */
static int path_field(sh_yaml *y, yaml_node_t *map, const char *key, char *out, size_t len,
                      int *line, sh_err *err)
{
    yaml_node_t *n = sh_yaml_get(y, map, key);
    char given[512] = "";
    if (!n || str_field(y, map, key, given, sizeof given, err))
        return n ? -1 : 0;
    if (line)
        *line = sh_yaml_line(n);
    if (cs_path_resolve(y->file, given, out, len))
        return sh_err_set(err, y->file, sh_yaml_line(n), "%s: the path is too long (fix: shorten "
                          "it)", key);
    return 0;
}

int cs_experiment_blame(const cs_experiment *e, int line, const char *path, const char *what,
                        sh_err *err)
{
    if (line <= 0 || access(path, F_OK) == 0)
        return -1; /* a fault inside the file: its own message names it */
    sh_err inner = *err;
    return sh_err_set(err, e->file, line, "%s (paths are relative to the experiment file's "
                      "folder): %s", what, inner.msg);
}

static int read_links(sh_yaml *y, yaml_node_t *map, cs_links *l, sh_err *err)
{
    static const char *const keys[] = {"loss", "delay_steps", "baud", "reward_loss", NULL};
    if (sh_yaml_expect(y, map, YAML_MAPPING_NODE, "links", err) ||
        sh_yaml_keys(y, map, keys, "links", err))
        return -1;
    double delay = l->delay_steps;
    if (num_field(y, map, "loss", 0, 1, &l->loss, err) ||
        num_field(y, map, "reward_loss", 0, 1, &l->reward_loss, err) ||
        num_field(y, map, "baud", 0, 1e9, &l->baud, err) ||
        num_field(y, map, "delay_steps", 0, 1000, &delay, err))
        return -1;
    /* A message takes 60 bits / baud: below 1 bit/s its time in us overflows
     * the bus's integer clock (1e-300 would be 6e307 us). */
    if (l->baud > 0 && l->baud < 1)
        return sh_err_set(err, y->file, sh_yaml_line(sh_yaml_get(y, map, "baud")), "baud = %g is "
                          "below 1 bit/s: one message would take %.3g s (fix: 0 for an unlimited "
                          "link, or a rate of at least 1 bit/s, e.g. 19200 as the ATRON's IR link)",
                          l->baud, 60 / l->baud);
    if (delay != floor(delay))
        return sh_err_set(err, y->file, sh_yaml_line(map), "delay_steps = %g must be a whole number "
                          "(fix: a whole number of communication steps, e.g. 2)", delay);
    l->delay_steps = (int)delay;
    return 0;
}

static int read_params(sh_yaml *y, yaml_node_t *map, cs_experiment *e, sh_err *err)
{
    if (sh_yaml_expect(y, map, YAML_MAPPING_NODE, "controller", err))
        return -1;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&y->doc, p->key);
        yaml_node_t *v = yaml_document_get_node(&y->doc, p->value);
        const char *name;
        if (sh_yaml_str(y, k, "controller parameter name", &name, err))
            return -1;
        if (e->n_params == CS_MAX_PARAMS)
            return sh_err_set(err, y->file, sh_yaml_line(k), "more than %d controller parameters "
                              "(fix: give only the parameters that differ from the FMU's defaults)",
                              CS_MAX_PARAMS);
        if (strlen(name) >= CS_NAME_MAX)
            return sh_err_set(err, y->file, sh_yaml_line(k), "parameter name %s is longer than %d "
                              "characters (fix: use a parameter name of the FMU)", name,
                              CS_NAME_MAX - 1);
        for (int i = 0; i < e->n_params; i++)
            if (strcmp(e->params[i].name, name) == 0)
                return sh_err_set(err, y->file, sh_yaml_line(k), "duplicate key '%s' in controller, "
                                  "first on line %d (fix: keep one of them)", name,
                                  e->params[i].line);
        cs_param *par = &e->params[e->n_params++];
        strcpy(par->name, name);
        par->line = sh_yaml_line(k);
        if (sh_yaml_num(y, v, name, &par->value, err))
            return -1;
    }
    return 0;
}

static int read_event(sh_yaml *y, yaml_node_t *map, cs_experiment *e, sh_err *err)
{
    static const char *const keys[] = {"iteration", "fault", "angle_deg", "reactivate", "links",
                                       "connect", "disconnect", "reconfigure", "sequence",
                                       NULL};
    if (sh_yaml_expect(y, map, YAML_MAPPING_NODE, "event", err) ||
        sh_yaml_keys(y, map, keys, "event", err))
        return -1;
    if (e->n_events == CS_MAX_EVENTS)
        return sh_err_set(err, y->file, sh_yaml_line(map), "more than %d events (fix: split the "
                          "experiment, or raise CS_MAX_EVENTS)", CS_MAX_EVENTS);
    cs_event *ev = &e->events[e->n_events];
    *ev = (cs_event){.line = sh_yaml_line(map), .links = e->links};
    yaml_node_t *it = sh_yaml_get(y, map, "iteration");
    if (!it)
        return sh_err_set(err, y->file, ev->line, "event without iteration (fix: add iteration: N)");
    if (sh_yaml_int(y, it, "iteration", &ev->iteration, err) ||
        in_range(y, it, "iteration", ev->iteration, 0, 1e9, err))
        return -1;
    yaml_node_t *fault = sh_yaml_get(y, map, "fault"), *react = sh_yaml_get(y, map, "reactivate");
    yaml_node_t *links = sh_yaml_get(y, map, "links");
    yaml_node_t *conn = sh_yaml_get(y, map, "connect"), *disc = sh_yaml_get(y, map, "disconnect");
    yaml_node_t *reconf = sh_yaml_get(y, map, "reconfigure"), *seq = sh_yaml_get(y, map, "sequence");
    if (!!fault + !!react + !!links + !!conn + !!disc + !!reconf + !!seq != 1)
        return sh_err_set(err, y->file, ev->line, "an event needs exactly one of fault, reactivate, "
                          "links, connect, disconnect, reconfigure, sequence (fix: one event per "
                          "action, both at the same iteration if need be)");
    if (seq) {
        ev->kind = CS_EV_SEQUENCE;
        if (path_field(y, map, "sequence", ev->sequence, sizeof ev->sequence, NULL, err))
            return -1;
    } else if (reconf) {
        ev->kind = CS_EV_RECONFIGURE;
        if (path_field(y, map, "reconfigure", ev->robot, sizeof ev->robot, NULL, err))
            return -1;
    } else if (conn || disc) {
        ev->kind = conn ? CS_EV_CONNECT : CS_EV_DISCONNECT;
        const char *s;
        if (sh_yaml_str(y, conn ? conn : disc, "connector", &s, err))
            return -1;
        const char *dot = strrchr(s, '.');
        char *end;
        long c = dot ? strtol(dot + 1, &end, 10) : -1;
        if (!dot || dot == s || *end || c < 0 || (size_t)(dot - s) >= sizeof ev->module)
            return sh_err_set(err, y->file, ev->line, "\"%s\" is not MODULE.CONNECTOR (fix: e.g. "
                              "x2.4)", s);
        memcpy(ev->module, s, (size_t)(dot - s));
        ev->connector = (int)c;
    } else if (links) {
        ev->kind = CS_EV_LINKS;
        if (read_links(y, links, &ev->links, err))
            return -1;
    } else {
        ev->kind = fault ? CS_EV_FAULT : CS_EV_REACTIVATE;
        if (str_field(y, map, fault ? "fault" : "reactivate", ev->module, sizeof ev->module, err))
            return -1;
        double deg = 0;
        if (num_field(y, map, "angle_deg", -360, 360, &deg, err))
            return -1;
        ev->angle = deg * 0.017453292519943295;
    }
    e->n_events++;
    return 0;
}

static int read_events(sh_yaml *y, yaml_node_t *seq, cs_experiment *e, sh_err *err)
{
    if (sh_yaml_expect(y, seq, YAML_SEQUENCE_NODE, "events", err))
        return -1;
    for (int i = 0; i < sh_yaml_len(seq); i++)
        if (read_event(y, sh_yaml_at(y, seq, i), e, err))
            return -1;
    return 0;
}

static int read_root(sh_yaml *y, yaml_node_t *root, cs_experiment *e, sh_err *err)
{
    static const char *const keys[] = {"name", "robot", "fmu", "profile", "period", "comm_step",
                                       "iterations", "reward_distance", "poses_every", "links",
                                       "controller", "events", "stop_on_fall", NULL};
    if (sh_yaml_keys(y, root, keys, "experiment", err))
        return -1;
    int iterations = e->iterations;
    if (str_field(y, root, "name", e->name, sizeof e->name, err) ||
        path_field(y, root, "robot", e->robot, sizeof e->robot, &e->robot_line, err) ||
        path_field(y, root, "fmu", e->fmu, sizeof e->fmu, &e->fmu_line, err) ||
        str_field(y, root, "profile", e->profile, sizeof e->profile, err) ||
        num_field(y, root, "period", 0.01, 1e4, &e->period, err) ||
        num_field(y, root, "comm_step", 1e-4, 10, &e->comm_step, err) ||
        int_field(y, root, "iterations", 1, 10000000, &iterations, err) ||
        num_field(y, root, "poses_every", 0, 1e4, &e->poses_every, err))
        return -1;
    e->iterations = iterations;
    yaml_node_t *n = sh_yaml_get(y, root, "comm_step");
    e->comm_step_line = n ? sh_yaml_line(n) : 0;
    n = sh_yaml_get(y, root, "period");
    e->period_line = n ? sh_yaml_line(n) : 0;
    n = sh_yaml_get(y, root, "profile");
    e->profile_line = n ? sh_yaml_line(n) : 0;
    n = sh_yaml_get(y, root, "stop_on_fall");
    if (n) {
        const char *s;
        if (sh_yaml_str(y, n, "stop_on_fall", &s, err))
            return -1;
        if (strcmp(s, "true") && strcmp(s, "false") && strcmp(s, "authors"))
            return sh_err_set(err, y->file, sh_yaml_line(n), "stop_on_fall \"%s\" is not true, "
                              "false or authors (fix: true ends the trial on our fall test: the "
                              "tilt test, for ATRON robots upside down; authors on the robot "
                              "file's falls: test)", s);
        e->stop_on_fall = !strcmp(s, "true") ? CS_STOP_TILT
                        : !strcmp(s, "authors") ? CS_STOP_AUTHORS : CS_STOP_NONE;
    }
    n = sh_yaml_get(y, root, "reward_distance");
    if (n) {
        const char *s;
        if (sh_yaml_str(y, n, "reward_distance", &s, err))
            return -1;
        if (strcmp(s, "horizontal") && strcmp(s, "3d"))
            return sh_err_set(err, y->file, sh_yaml_line(n), "reward_distance \"%s\" is unknown "
                              "(fix: use horizontal or 3d)", s);
        e->horizontal_reward = strcmp(s, "horizontal") == 0;
    }
    if ((n = sh_yaml_get(y, root, "links")) && read_links(y, n, &e->links, err))
        return -1;
    if ((n = sh_yaml_get(y, root, "controller")) && read_params(y, n, e, err))
        return -1;
    if ((n = sh_yaml_get(y, root, "events")) && read_events(y, n, e, err))
        return -1;
    return 0;
}

/* A period between communication steps would put a boundary between
 * steps, and the distance would be of a different time. */
int cs_experiment_check_period(const cs_experiment *e, sh_err *err)
{
    double steps = e->period / e->comm_step;
    if (steps >= 1 - 1e-9 && fabs(steps - round(steps)) <= 1e-6 * steps)
        return 0;
    return sh_err_set(err, e->file, e->period_line, "period %g s is not a whole number of "
                      "communication steps of %g s (fix: a multiple of comm_step, e.g. %g)",
                      e->period, e->comm_step, e->comm_step * fmax(1, round(steps)));
}

int cs_experiment_load(const char *file, cs_experiment *e, sh_err *err)
{
    return cs_experiment_load_text(file, NULL, e, err);
}

int cs_experiment_load_text(const char *file, const char *text, cs_experiment *e, sh_err *err)
{
    cs_experiment_defaults(e);
    if (strlen(file) >= sizeof e->file)
        return sh_err_set(err, file, 0, "the path has %zu characters, more than %zu (fix: give a "
                          "shorter path)", strlen(file), sizeof e->file - 1);
    snprintf(e->file, sizeof e->file, "%s", file);
    sh_yaml y;
    if (text ? sh_yaml_load_text(&y, e->file, text, err) : sh_yaml_load(&y, e->file, err))
        return -1;
    int rc = read_root(&y, sh_yaml_root(&y), e, err);
    sh_yaml_free(&y);
    return rc;
}
