/* rb_parse: robot file (YAML) -> rb_model fields, with located errors.
 * Positions stay in lattice units here; rb_model_load places them. */
#include "robot/rb_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_math.h"
#include "common/sh_yaml.h"

static int rb_parse_rot(sh_yaml *y, yaml_node_t *n, double R[9], sh_err *err)
{
    sh_m3_identity(R);
    if (!n)
        return 0;
    if (sh_yaml_expect(y, n, YAML_SEQUENCE_NODE, "rot", err))
        return -1;
    for (int i = 0; i < sh_yaml_len(n); i++) {
        yaml_node_t *e = sh_yaml_at(y, n, i);
        if (e->type != YAML_SEQUENCE_NODE || sh_yaml_len(e) != 2)
            return sh_err_set(err, y->file, sh_yaml_line(e),
                              "each rot entry must be [axis, degrees] (fix: "
                              "write e.g. [z, 45])");
        const char *ax;
        double deg, Ri[9];
        if (sh_yaml_str(y, sh_yaml_at(y, e, 0), "rot axis", &ax, err) ||
            sh_yaml_num(y, sh_yaml_at(y, e, 1), "rot degrees", &deg, err))
            return -1;
        if (strlen(ax) != 1 || ax[0] < 'x' || ax[0] > 'z')
            return sh_err_set(err, y->file, sh_yaml_line(e),
                              "unknown rotation axis '%s' (fix: use x, y or z)",
                              ax);
        /* Beyond this, deg * pi overflows (1e308 -> inf -> a NaN matrix
         * that ODE asserts on); no robot needs more than a turn. */
        if (fabs(deg) > 360)
            return sh_err_set(err, y->file, sh_yaml_line(e),
                              "rot angle %g deg about %s is out of range (fix: "
                              "an angle within +-360 deg)", deg, ax);
        sh_m3_axis(Ri, ax[0] - 'x', deg * SH_PI / 180.0);
        sh_m3_mul(R, Ri, R);
    }
    return 0;
}

static int rb_parse_name(sh_yaml *y, yaml_node_t *n, char out[RB_NAME_MAX],
                         sh_err *err)
{
    const char *s;
    if (sh_yaml_str(y, n, "module name", &s, err))
        return -1;
    size_t len = strlen(s);
    if (len == 0 || len >= RB_NAME_MAX || strchr(s, '.') || strchr(s, ' '))
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "bad module name '%s' (fix: 1 to %d characters, no "
                          "dots or spaces)", s, RB_NAME_MAX - 1);
    memcpy(out, s, len + 1);
    return 0;
}

static int rb_parse_pose(sh_yaml *y, yaml_node_t *n, rb_module *mod,
                         sh_err *err)
{
    const mt_type *t = mt_get(mod->type);
    double deg[MT_MAX_JOINTS] = {0};
    if (n && sh_yaml_nums(y, n, "pose", t->n_joint, t->n_joint, deg, NULL, err))
        return -1;
    for (int j = 0; j < t->n_joint; j++)
        if (fabs(deg[j]) > 360)
            return sh_err_set(err, y->file, sh_yaml_line(n),
                              "pose %g deg of joint %d is out of range (fix: an "
                              "angle within +-360 deg)", deg[j], j);
    for (int j = 0; j < t->n_joint; j++) {
        mod->pose[j] = deg[j] * SH_PI / 180.0;
        const mt_joint *jt = &t->joint[j];
        if (jt->limited && (mod->pose[j] < jt->lo - 1e-9 ||
                            mod->pose[j] > jt->hi + 1e-9))
            return sh_err_set(err, y->file, sh_yaml_line(n),
                              "pose %g deg of joint %d is outside the joint "
                              "limits [%g, %g] deg (fix: choose an angle "
                              "inside the limits)", deg[j], j,
                              jt->lo * 180.0 / SH_PI, jt->hi * 180.0 / SH_PI);
    }
    return 0;
}

static int rb_parse_module(sh_yaml *y, yaml_node_t *n, rb_model *m,
                           double lattice, sh_err *err)
{
    static const char *const keys[] = {"name", "type", "pos", "rot", "pose", NULL};
    if (sh_yaml_expect(y, n, YAML_MAPPING_NODE, "a module entry", err) ||
        sh_yaml_keys(y, n, keys, "a module entry", err))
        return -1;
    if (m->n_mod >= RB_MAX_MODULES)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "more than %d modules (fix: split the robot or raise "
                          "RB_MAX_MODULES)", RB_MAX_MODULES);
    rb_module *mod = &m->mod[m->n_mod];
    mod->line = sh_yaml_line(n);
    yaml_node_t *nn = sh_yaml_get(y, n, "name"), *tn = sh_yaml_get(y, n, "type"),
                *pn = sh_yaml_get(y, n, "pos");
    if (!nn || !tn || !pn)
        return sh_err_set(err, y->file, mod->line,
                          "a module needs name, type and pos (fix: add the "
                          "missing key)");
    const char *type;
    if (rb_parse_name(y, nn, mod->name, err) ||
        sh_yaml_str(y, tn, "module type", &type, err))
        return -1;
    if (rb_model_find(m, mod->name) >= 0)
        return sh_err_set(err, y->file, sh_yaml_line(nn),
                          "duplicate module name '%s' (fix: give every module "
                          "a unique name)", mod->name);
    int id = mt_find(type);
    if (id < 0)
        return sh_err_set(err, y->file, sh_yaml_line(tn),
                          "unknown module type '%s' (fix: use one of %s)", type,
                          mt_names());
    mod->type = (mt_id)id;
    if (sh_yaml_nums(y, pn, "pos", 3, 3, mod->pos, NULL, err) ||
        rb_parse_rot(y, sh_yaml_get(y, n, "rot"), mod->R, err) ||
        rb_parse_pose(y, sh_yaml_get(y, n, "pose"), mod, err))
        return -1;
    for (int k = 0; k < 3; k++)
        if (fabs(mod->pos[k]) > RB_MAX_POS)
            return sh_err_set(err, y->file, sh_yaml_line(pn),
                              "pos %g is out of range (fix: lattice units "
                              "within +-%d)", mod->pos[k], RB_MAX_POS);
    double unit = lattice > 0 ? lattice : mt_get(mod->type)->lattice;
    for (int k = 0; k < 3; k++)
        mod->pos[k] *= unit;
    m->n_mod++;
    return 0;
}

/* "name.index" -> module and connector, checked against the type. */
static int rb_parse_end(sh_yaml *y, yaml_node_t *n, const rb_model *m, int *mod,
                        int *con, sh_err *err)
{
    const char *s;
    if (sh_yaml_str(y, n, "connection end", &s, err))
        return -1;
    const char *dot = strrchr(s, '.');
    char name[RB_NAME_MAX];
    size_t len = dot ? (size_t)(dot - s) : 0;
    char *end = NULL;
    long c = dot ? strtol(dot + 1, &end, 10) : -1;
    if (!dot || len == 0 || len >= RB_NAME_MAX || end == dot + 1 || *end)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "connection end '%s' is not module.connector (fix: "
                          "write e.g. x1.7)", s);
    memcpy(name, s, len);
    name[len] = '\0';
    *mod = rb_model_find(m, name);
    if (*mod < 0)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "unknown module '%s' in connection (fix: use a name "
                          "from the modules list)", name);
    const mt_type *t = mt_get(m->mod[*mod].type);
    if (c < 0 || c >= t->n_conn)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "module '%s' (%s) has no connector %ld (fix: use 0 to "
                          "%d)", name, t->name, c, t->n_conn - 1);
    *con = (int)c;
    return 0;
}

static int rb_parse_link(sh_yaml *y, yaml_node_t *n, rb_model *m, sh_err *err)
{
    if (n->type != YAML_SEQUENCE_NODE || sh_yaml_len(n) != 2)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "a connection must be [module.connector, "
                          "module.connector] (fix: write e.g. [x1.7, x2.4])");
    rb_link *l = &m->link[m->n_link];
    l->line = sh_yaml_line(n);
    for (int k = 0; k < 2; k++)
        if (rb_parse_end(y, sh_yaml_at(y, n, k), m, &l->mod[k], &l->con[k], err))
            return -1;
    m->n_link++;
    return 0;
}

/* up: [x, y, z], the robot's up axis as built; a robot built on its back
 * says [0, -1, 0]. */
static int rb_parse_up(sh_yaml *y, yaml_node_t *n, rb_model *m, sh_err *err)
{
    int count;
    if (sh_yaml_nums(y, n, "up", 3, 3, m->up, &count, err))
        return -1;
    double len = sh_v3_norm(m->up);
    if (!(len > 1e-9) || !isfinite(len))
        return sh_err_set(err, y->file, sh_yaml_line(n), "up [%g, %g, %g] has no direction (fix: "
                          "a non-zero vector, e.g. [0, 1, 0])", m->up[0], m->up[1], m->up[2]);
    for (int k = 0; k < 3; k++)
        m->up[k] /= len;
    return 0;
}

static int rb_parse_params(sh_yaml *y, yaml_node_t *n, rb_model *m, sh_err *err)
{
    static const char *const keys[] = {"settle", "up", NULL};
    m->settle = 1.0;
    sh_v3_set(m->up, 0, 1, 0);
    if (!n)
        return 0;
    if (sh_yaml_expect(y, n, YAML_MAPPING_NODE, "parameters", err) ||
        sh_yaml_keys(y, n, keys, "parameters", err))
        return -1;
    yaml_node_t *s = sh_yaml_get(y, n, "settle"), *up = sh_yaml_get(y, n, "up");
    if (s && sh_yaml_num(y, s, "settle", &m->settle, err))
        return -1;
    if (s && (m->settle < 0 || m->settle > 60))
        return sh_err_set(err, y->file, sh_yaml_line(s),
                          "settle %g s is out of range (fix: 0 to 60 s)",
                          m->settle);
    return up ? rb_parse_up(y, up, m, err) : 0;
}

/* falls: {module: NAME, below_m: H | bank_above_deg: A, every: S, more_than: N} */
static int rb_parse_falls(sh_yaml *y, yaml_node_t *n, rb_model *m, sh_err *err)
{
    static const char *const keys[] = {"module", "below_m", "bank_above_deg", "every",
                                       "more_than", NULL};
    rb_falls *f = &m->falls;
    *f = (rb_falls){RB_FALL_NONE, -1, 0, 0, 0};
    if (!n)
        return 0;
    if (sh_yaml_expect(y, n, YAML_MAPPING_NODE, "falls", err) ||
        sh_yaml_keys(y, n, keys, "falls", err))
        return -1;
    yaml_node_t *mn = sh_yaml_get(y, n, "module"), *below = sh_yaml_get(y, n, "below_m"),
                *bank = sh_yaml_get(y, n, "bank_above_deg"), *every = sh_yaml_get(y, n, "every"),
                *limit = sh_yaml_get(y, n, "more_than");
    if (!mn || !every || !limit || !below == !bank)
        return sh_err_set(err, y->file, sh_yaml_line(n), "falls needs module, every, more_than "
                          "and one of below_m or bank_above_deg (fix: e.g. {module: o1, below_m: "
                          "0.05, every: 0.5, more_than: 25})");
    const char *name;
    if (sh_yaml_str(y, mn, "falls module", &name, err) ||
        sh_yaml_num(y, below ? below : bank, below ? "below_m" : "bank_above_deg", &f->value,
                    err) ||
        sh_yaml_num(y, every, "every", &f->every, err) ||
        sh_yaml_int(y, limit, "more_than", &f->more_than, err))
        return -1;
    if ((f->mod = rb_model_find(m, name)) < 0)
        return sh_err_set(err, y->file, sh_yaml_line(mn), "falls: unknown module '%s' (fix: use "
                          "a name from the modules list)", name);
    if (f->every <= 0 || f->every > 3600 || f->more_than < 0)
        return sh_err_set(err, y->file, sh_yaml_line(n), "falls: every %g s or more_than %d is "
                          "out of range (fix: every 0 to 3600 s, more_than >= 0)", f->every,
                          f->more_than);
    f->kind = below ? RB_FALL_BELOW : RB_FALL_BANK_ABOVE;
    if (bank)
        f->value *= SH_PI / 180;
    return 0;
}

static int rb_parse_lists(sh_yaml *y, yaml_node_t *root, rb_model *m, sh_err *err)
{
    double lattice = 0;
    yaml_node_t *ln = sh_yaml_get(y, root, "lattice");
    if (ln && sh_yaml_num(y, ln, "lattice", &lattice, err))
        return -1;
    if (ln && (lattice <= 0 || lattice > 1))
        return sh_err_set(err, y->file, sh_yaml_line(ln),
                          "lattice %g m is out of range (fix: metres per "
                          "lattice unit, e.g. 0.08 for ATRON)", lattice);
    yaml_node_t *mods = sh_yaml_get(y, root, "modules");
    if (!mods)
        return sh_err_set(err, y->file, 1, "no 'modules' list (fix: add "
                          "modules: with one entry per module)");
    if (sh_yaml_expect(y, mods, YAML_SEQUENCE_NODE, "modules", err))
        return -1;
    for (int i = 0; i < sh_yaml_len(mods); i++)
        if (rb_parse_module(y, sh_yaml_at(y, mods, i), m, lattice, err))
            return -1;
    if (m->n_mod == 0)
        return sh_err_set(err, y->file, sh_yaml_line(mods),
                          "the modules list is empty (fix: add a module)");
    yaml_node_t *links = sh_yaml_get(y, root, "connections");
    if (links && sh_yaml_expect(y, links, YAML_SEQUENCE_NODE, "connections", err))
        return -1;
    int nl = links ? sh_yaml_len(links) : 0;
    if (nl > RB_MAX_MODULES * 4)
        return sh_err_set(err, y->file, sh_yaml_line(links),
                          "too many connections (fix: at most %d)",
                          RB_MAX_MODULES * 4);
    for (int i = 0; i < nl; i++)
        if (rb_parse_link(y, sh_yaml_at(y, links, i), m, err))
            return -1;
    return rb_parse_params(y, sh_yaml_get(y, root, "parameters"), m, err) ||
           rb_parse_falls(y, sh_yaml_get(y, root, "falls"), m, err);
}

int rb_parse(const char *file, const char *text, rb_model *m, sh_err *err)
{
    static const char *const keys[] = {"name", "description", "lattice",
                                       "modules", "connections", "parameters",
                                       "falls", NULL};
    sh_yaml y;
    if (text ? sh_yaml_load_text(&y, file, text, err) : sh_yaml_load(&y, file, err))
        return -1;
    yaml_node_t *root = sh_yaml_root(&y);
    const char *name = "";
    yaml_node_t *nn = sh_yaml_get(&y, root, "name");
    int rc = sh_yaml_keys(&y, root, keys, "the robot file", err);
    if (!rc && nn)
        rc = sh_yaml_str(&y, nn, "name", &name, err);
    if (!rc) {
        snprintf(m->name, sizeof m->name, "%s", name);
        rc = rb_parse_lists(&y, root, m, err);
    }
    sh_yaml_free(&y);
    return rc;
}
