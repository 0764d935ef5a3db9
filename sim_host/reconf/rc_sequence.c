/* rc_sequence: the sequence-file reader. */
#include "reconf/rc_sequence.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_yaml.h"

#define RC_DEG 0.017453292519943295

typedef struct {
    sh_yaml *y;
    const rb_model *m;
    sh_err *err;
} rc_ctx;

static int module_of(rc_ctx *c, yaml_node_t *n, const char *name, int *out)
{
    *out = rb_model_find(c->m, name);
    if (*out < 0)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(n), "no module named %s in %s (fix: "
                          "use a module name of the robot file)", name, c->m->file);
    return 0;
}

static int module_field(rc_ctx *c, yaml_node_t *n, const char *what, int *out)
{
    const char *s;
    if (sh_yaml_str(c->y, n, what, &s, c->err))
        return -1;
    return module_of(c, n, s, out);
}

/* "module.connector" of the robot; male: the connector must be male. */
static int conn_field(rc_ctx *c, yaml_node_t *n, int male, int *mod, int *con)
{
    const char *s;
    if (sh_yaml_str(c->y, n, "connector", &s, c->err))
        return -1;
    const char *dot = strrchr(s, '.');
    char name[RB_NAME_MAX], *end;
    long k = dot ? strtol(dot + 1, &end, 10) : -1;
    if (!dot || dot == s || *end || k < 0 || (size_t)(dot - s) >= sizeof name)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(n), "\"%s\" is not MODULE.CONNECTOR "
                          "(fix: e.g. y1.0)", s);
    memcpy(name, s, (size_t)(dot - s));
    name[dot - s] = 0;
    if (module_of(c, n, name, mod))
        return -1;
    const mt_type *t = mt_get(c->m->mod[*mod].type);
    if (k >= t->n_conn)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(n), "module %s (%s) has no connector "
                          "%ld (fix: use 0 to %d)", name, t->name, k, t->n_conn - 1);
    if (male && !t->conn[k].male)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(n), "%s is a female connector; only "
                          "the male side releases (fix: name the male end of the latch)", s);
    *con = (int)k;
    return 0;
}

/* [a.c, b.k]: one male and one female end, stored male first. */
static int link_field(rc_ctx *c, yaml_node_t *n, rc_link *l)
{
    if (sh_yaml_expect(c->y, n, YAML_SEQUENCE_NODE, "connection", c->err))
        return -1;
    if (sh_yaml_len(n) != 2)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(n), "a connection must be "
                          "[module.connector, module.connector] (fix: write e.g. [y4.2, y3.1])");
    l->line = sh_yaml_line(n);
    for (int i = 0; i < 2; i++)
        if (conn_field(c, sh_yaml_at(c->y, n, i), 0, &l->mod[i], &l->con[i]))
            return -1;
    int m0 = mt_get(c->m->mod[l->mod[0]].type)->conn[l->con[0]].male;
    int m1 = mt_get(c->m->mod[l->mod[1]].type)->conn[l->con[1]].male;
    if (l->mod[0] == l->mod[1])
        return sh_err_set(c->err, c->y->file, l->line, "connection %s.%d - %s.%d latches module "
                          "%s to itself (fix: a latch joins two modules)", c->m->mod[l->mod[0]].name,
                          l->con[0], c->m->mod[l->mod[1]].name, l->con[1],
                          c->m->mod[l->mod[0]].name);
    if (m0 == m1)
        return sh_err_set(c->err, c->y->file, l->line, "connection %s.%d - %s.%d joins two %s "
                          "connectors (fix: a latch joins a male and a female connector)",
                          c->m->mod[l->mod[0]].name, l->con[0], c->m->mod[l->mod[1]].name,
                          l->con[1], m0 ? "male" : "female");
    if (!m0) {
        int t = l->mod[0], k = l->con[0];
        l->mod[0] = l->mod[1], l->con[0] = l->con[1];
        l->mod[1] = t, l->con[1] = k;
    }
    return 0;
}

static int read_turn(rc_ctx *c, yaml_node_t *map, rc_step *st)
{
    if (sh_yaml_expect(c->y, map, YAML_MAPPING_NODE, "turn", c->err))
        return -1;
    st->kind = RC_TURN;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&c->y->doc, p->key);
        yaml_node_t *v = yaml_document_get_node(&c->y->doc, p->value);
        if (st->n_turn == RC_MAX_TURNS)
            return sh_err_set(c->err, c->y->file, sh_yaml_line(k), "more than %d modules in one "
                              "turn (fix: split it into two turn steps)", RC_MAX_TURNS);
        int i = st->n_turn;
        double deg;
        if (module_field(c, k, "module", &st->turn_mod[i]) ||
            sh_yaml_num(c->y, v, "turn angle", &deg, c->err))
            return -1;
        for (int j = 0; j < i; j++)
            if (st->turn_mod[j] == st->turn_mod[i])
                return sh_err_set(c->err, c->y->file, sh_yaml_line(k), "module %s turns twice in "
                                  "one step (fix: add the angles, or use two steps)",
                                  c->m->mod[st->turn_mod[i]].name);
        if (deg == 0 || fabs(deg) > 720)
            return sh_err_set(c->err, c->y->file, sh_yaml_line(v), "turn angle %g deg is out of "
                              "range (fix: a signed angle in [-720, 720] deg, not 0; the sign is "
                              "the sense)", deg);
        if (mt_get(c->m->mod[st->turn_mod[i]].type)->n_joint != 1)
            return sh_err_set(c->err, c->y->file, sh_yaml_line(k), "module %s has %d joints; "
                              "turn is for ATRON modules (fix: turn ATRON modules only)",
                              c->m->mod[st->turn_mod[i]].name,
                              mt_get(c->m->mod[st->turn_mod[i]].type)->n_joint);
        st->turn_rad[i] = deg * RC_DEG;
        st->n_turn++;
    }
    if (st->n_turn == 0)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(map), "turn names no module (fix: "
                          "e.g. {turn: {x3: 90}})");
    return 0;
}

static int read_expect(rc_ctx *c, yaml_node_t *seq, rc_step *st)
{
    if (sh_yaml_expect(c->y, seq, YAML_SEQUENCE_NODE, "expect", c->err))
        return -1;
    if (sh_yaml_len(seq) > RC_MAX_EXPECT)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(seq), "more than %d expected latches "
                          "(fix: a module has at most 4 male connectors)", RC_MAX_EXPECT);
    for (int i = 0; i < sh_yaml_len(seq); i++) {
        rc_link *l = &st->expect[st->n_expect];
        if (link_field(c, sh_yaml_at(c->y, seq, i), l))
            return -1;
        if (l->mod[0] != st->mod)
            return sh_err_set(c->err, c->y->file, l->line, "expected latch %s.%d - %s.%d is not "
                              "made by %s (fix: connect_all makes the latches of its module's "
                              "male connectors)", c->m->mod[l->mod[0]].name, l->con[0],
                              c->m->mod[l->mod[1]].name, l->con[1], c->m->mod[st->mod].name);
        st->n_expect++;
    }
    return 0;
}

static int read_step(rc_ctx *c, yaml_node_t *map, rc_step *st)
{
    static const char *const keys[] = {"turn", "connect_all", "expect", "release", "wait", NULL};
    if (sh_yaml_expect(c->y, map, YAML_MAPPING_NODE, "step", c->err) ||
        sh_yaml_keys(c->y, map, keys, "step", c->err))
        return -1;
    *st = (rc_step){.line = sh_yaml_line(map)};
    yaml_node_t *turn = sh_yaml_get(c->y, map, "turn"), *conn = sh_yaml_get(c->y, map, "connect_all");
    yaml_node_t *rel = sh_yaml_get(c->y, map, "release"), *wait = sh_yaml_get(c->y, map, "wait");
    yaml_node_t *exp = sh_yaml_get(c->y, map, "expect");
    if (!!turn + !!conn + !!rel + !!wait != 1)
        return sh_err_set(c->err, c->y->file, st->line, "a step needs exactly one of turn, "
                          "connect_all, release, wait (fix: one action per step)");
    if (exp && !conn)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(exp), "expect belongs to a connect_all "
                          "step (fix: move it there)");
    if (turn)
        return read_turn(c, turn, st);
    if (conn) {
        st->kind = RC_CONNECT_ALL;
        return module_field(c, conn, "connect_all", &st->mod) || (exp && read_expect(c, exp, st))
                   ? -1 : 0;
    }
    if (rel) {
        st->kind = RC_RELEASE;
        return conn_field(c, rel, 1, &st->mod, &st->con);
    }
    st->kind = RC_WAIT;
    if (sh_yaml_num(c->y, wait, "wait", &st->wait_s, c->err))
        return -1;
    if (!(st->wait_s > 0 && st->wait_s <= 600))
        return sh_err_set(c->err, c->y->file, sh_yaml_line(wait), "wait %g s is out of range "
                          "(fix: seconds in (0, 600])", st->wait_s);
    return 0;
}

static int read_target(rc_ctx *c, yaml_node_t *map, rc_sequence *s)
{
    static const char *const keys[] = {"connections", "feet", NULL};
    if (sh_yaml_expect(c->y, map, YAML_MAPPING_NODE, "target", c->err) ||
        sh_yaml_keys(c->y, map, keys, "target", c->err))
        return -1;
    yaml_node_t *conns = sh_yaml_get(c->y, map, "connections"), *feet = sh_yaml_get(c->y, map, "feet");
    if (!conns)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(map), "target without connections "
                          "(fix: list the connection graph the sequence must end in)");
    if (sh_yaml_expect(c->y, conns, YAML_SEQUENCE_NODE, "connections", c->err))
        return -1;
    if (sh_yaml_len(conns) > RC_MAX_TARGET)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(conns), "more than %d connections "
                          "(fix: raise RC_MAX_TARGET)", RC_MAX_TARGET);
    for (int i = 0; i < sh_yaml_len(conns); i++)
        if (link_field(c, sh_yaml_at(c->y, conns, i), &s->target[s->n_target++]))
            return -1;
    if (!feet)
        return 0;
    if (sh_yaml_expect(c->y, feet, YAML_SEQUENCE_NODE, "feet", c->err))
        return -1;
    if (sh_yaml_len(feet) > RC_MAX_FEET)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(feet), "more than %d feet (fix: "
                          "list the modules that touch the ground)", RC_MAX_FEET);
    for (int i = 0; i < sh_yaml_len(feet); i++)
        if (module_field(c, sh_yaml_at(c->y, feet, i), "foot", &s->feet[s->n_feet++]))
            return -1;
    return 0;
}

static int read_root(rc_ctx *c, yaml_node_t *root, rc_sequence *s)
{
    static const char *const keys[] = {"name", "robot", "hold", "steps", "target", NULL};
    if (sh_yaml_keys(c->y, root, keys, "sequence", c->err))
        return -1;
    const char *str;
    yaml_node_t *n;
    if ((n = sh_yaml_get(c->y, root, "name"))) {
        if (sh_yaml_str(c->y, n, "name", &str, c->err))
            return -1;
        snprintf(s->name, sizeof s->name, "%s", str);
    }
    if ((n = sh_yaml_get(c->y, root, "robot"))) {
        if (sh_yaml_str(c->y, n, "robot", &str, c->err))
            return -1;
        snprintf(s->robot, sizeof s->robot, "%s", str);
    }
    if ((n = sh_yaml_get(c->y, root, "hold"))) {
        if (sh_yaml_expect(c->y, n, YAML_SEQUENCE_NODE, "hold", c->err))
            return -1;
        for (int i = 0; i < sh_yaml_len(n) && i < RB_MAX_MODULES; i++)
            if (module_field(c, sh_yaml_at(c->y, n, i), "hold", &s->hold[s->n_hold++]))
                return -1;
    }
    yaml_node_t *steps = sh_yaml_get(c->y, root, "steps"), *target = sh_yaml_get(c->y, root, "target");
    if (!steps || !target)
        return sh_err_set(c->err, c->y->file, 1, "a sequence needs steps and target (fix: add "
                          "the missing key; see robots/sequences/README.md)");
    if (sh_yaml_expect(c->y, steps, YAML_SEQUENCE_NODE, "steps", c->err))
        return -1;
    if (sh_yaml_len(steps) == 0 || sh_yaml_len(steps) > RC_MAX_STEPS)
        return sh_err_set(c->err, c->y->file, sh_yaml_line(steps), "%d steps (fix: 1 to %d)",
                          sh_yaml_len(steps), RC_MAX_STEPS);
    for (int i = 0; i < sh_yaml_len(steps); i++)
        if (read_step(c, sh_yaml_at(c->y, steps, i), &s->step[s->n_step++]))
            return -1;
    return read_target(c, target, s);
}

int rc_sequence_load(const char *file, const rb_model *m, rc_sequence *s, sh_err *err)
{
    memset(s, 0, sizeof *s);
    snprintf(s->file, sizeof s->file, "%s", file);
    sh_yaml y;
    if (sh_yaml_load(&y, file, err))
        return -1;
    rc_ctx c = {&y, m, err};
    int rc = read_root(&c, sh_yaml_root(&y), s);
    sh_yaml_free(&y);
    return rc;
}

bool rc_sequence_drives(const rc_sequence *s, int mod)
{
    for (int i = 0; i < s->n_hold; i++)
        if (s->hold[i] == mod)
            return true;
    for (int k = 0; k < s->n_step; k++) {
        const rc_step *st = &s->step[k];
        for (int i = 0; i < st->n_turn; i++)
            if (st->turn_mod[i] == mod)
                return true;
        if ((st->kind == RC_CONNECT_ALL || st->kind == RC_RELEASE) && st->mod == mod)
            return true;
    }
    return false;
}

double rc_sequence_min_s(const rc_sequence *s, const rb_model *m)
{
    double t = 0;
    for (int k = 0; k < s->n_step; k++) {
        const rc_step *st = &s->step[k];
        if (st->kind == RC_WAIT)
            t += st->wait_s;
        double longest = 0;
        for (int i = 0; i < st->n_turn; i++)
            longest = fmax(longest, fabs(st->turn_rad[i]));
        if (st->n_turn)
            t += longest / mt_get(m->mod[st->turn_mod[0]].type)->joint[0].max_vel;
    }
    return t;
}
