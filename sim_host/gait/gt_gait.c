/* gt_gait: gait file parsing and per-step application. */
#include "gait/gt_gait.h"

#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_math.h"
#include "common/sh_yaml.h"

#define GT_DEG (SH_PI / 180.0)

static int gt_parse_actions(sh_yaml *y, yaml_node_t *n, gt_entry *e, sh_err *err)
{
    static const char *const names[] = {"stop", "cw", "ccw"};
    if (sh_yaml_expect(y, n, YAML_SEQUENCE_NODE, "random", err))
        return -1;
    e->n = sh_yaml_len(n);
    if (e->n < 1 || e->n > GT_MAX_CHOICES)
        return sh_err_set(err, y->file, sh_yaml_line(n), "random needs 1 to %d "
                          "actions (fix: e.g. [stop, cw, ccw])", GT_MAX_CHOICES);
    for (int i = 0; i < e->n; i++) {
        const char *s;
        if (sh_yaml_str(y, sh_yaml_at(y, n, i), "random action", &s, err))
            return -1;
        int k = 0;
        while (k < 3 && strcmp(s, names[k]) != 0)
            k++;
        if (k == 3)
            return sh_err_set(err, y->file, sh_yaml_line(n), "unknown action "
                              "'%s' (fix: use stop, cw or ccw)", s);
        e->v[i] = k;
    }
    return 0;
}

static int gt_parse_degs(sh_yaml *y, yaml_node_t *n, const char *what,
                         gt_entry *e, sh_err *err)
{
    int max = e->kind == GT_TABLE ? GT_MAX_ROWS : GT_MAX_CHOICES;
    if (sh_yaml_nums(y, n, what, 1, max, e->v, &e->n, err))
        return -1;
    for (int i = 0; i < e->n; i++)
        e->v[i] *= GT_DEG;
    return 0;
}

/* Exactly one action key per entry. */
static int gt_parse_action(sh_yaml *y, yaml_node_t *n, gt_entry *e, sh_err *err)
{
    static const char *const acts[] = {"position_deg", "velocity_dps",
                                       "table_deg", "random", "random_deg"};
    int found = -1;
    for (int k = 0; k < 5; k++)
        if (sh_yaml_get(y, n, acts[k])) {
            if (found >= 0)
                return sh_err_set(err, y->file, sh_yaml_line(n), "entry has "
                                  "both %s and %s (fix: keep one action per "
                                  "entry)", acts[found], acts[k]);
            found = k;
        }
    if (found < 0)
        return sh_err_set(err, y->file, sh_yaml_line(n), "entry has no action "
                          "(fix: add position_deg, velocity_dps, table_deg, "
                          "random or random_deg)");
    yaml_node_t *v = sh_yaml_get(y, n, acts[found]);
    e->kind = (gt_kind)found;
    switch (e->kind) {
    case GT_POSITION:
        if (sh_yaml_num(y, v, acts[found], &e->value, err))
            return -1;
        e->value *= GT_DEG;
        return 0;
    case GT_VELOCITY:
        if (sh_yaml_num(y, v, acts[found], &e->value, err))
            return -1;
        e->value *= GT_DEG;
        return 0;
    case GT_RANDOM_ACT:
        return gt_parse_actions(y, v, e, err);
    default:
        return gt_parse_degs(y, v, acts[found], e, err);
    }
}

/* Set-points of joint-limited joints must lie within the limits. */
static int gt_check_limits(sh_yaml *y, yaml_node_t *n, const gt_entry *e,
                           const rb_module *md, int j, sh_err *err)
{
    const mt_joint *jt = &mt_get(md->type)->joint[j];
    if (!jt->limited || e->kind == GT_VELOCITY || e->kind == GT_RANDOM_ACT)
        return 0;
    int cnt = e->kind == GT_POSITION ? 1 : e->n;
    for (int i = 0; i < cnt; i++) {
        double a = md->pose[j] + (e->kind == GT_POSITION ? e->value : e->v[i]);
        if (a < jt->lo - 1e-9 || a > jt->hi + 1e-9)
            return sh_err_set(err, y->file, sh_yaml_line(n), "set-point %.0f deg "
                              "(pose + offset) of %s joint %d is outside [%.0f, "
                              "%.0f] deg (fix: use a smaller offset)",
                              a / GT_DEG, md->name, j, jt->lo / GT_DEG,
                              jt->hi / GT_DEG);
    }
    return 0;
}

static int gt_assign(sh_yaml *y, yaml_node_t *n, gt_gait *g, const rb_model *m,
                     const char *pat, int joint, const gt_entry *e, sh_err *err)
{
    int hits = 0;
    for (int i = 0; i < m->n_mod; i++) {
        if (fnmatch(pat, m->mod[i].name, 0) != 0)
            continue;
        int nj = mt_get(m->mod[i].type)->n_joint;
        if (joint >= nj)
            return sh_err_set(err, y->file, sh_yaml_line(n), "module %s has no "
                              "joint %d (fix: use 0 to %d)", m->mod[i].name,
                              joint, nj - 1);
        for (int j = 0; j < nj; j++) {
            if (joint >= 0 && j != joint)
                continue;
            if (gt_check_limits(y, n, e, &m->mod[i], j, err))
                return -1;
            g->entry[i][j] = *e;
            hits++;
        }
    }
    if (!hits)
        return sh_err_set(err, y->file, sh_yaml_line(n), "modules '%s' matches "
                          "no module of robot %s (fix: use a module name or a "
                          "glob such as 'leg*')", pat, m->name);
    return 0;
}

static int gt_parse_entry(sh_yaml *y, yaml_node_t *n, gt_gait *g,
                          const rb_model *m, sh_err *err)
{
    static const char *const keys[] = {"modules", "joint", "position_deg",
                                       "velocity_dps", "table_deg", "random",
                                       "random_deg", NULL};
    if (sh_yaml_expect(y, n, YAML_MAPPING_NODE, "a gait entry", err) ||
        sh_yaml_keys(y, n, keys, "a gait entry", err))
        return -1;
    yaml_node_t *mn = sh_yaml_get(y, n, "modules"), *jn = sh_yaml_get(y, n, "joint");
    const char *pat;
    int joint = -1;
    gt_entry e;
    memset(&e, 0, sizeof e);
    if (!mn)
        return sh_err_set(err, y->file, sh_yaml_line(n), "entry needs 'modules' "
                          "(fix: add modules: \"*\" or a name)");
    if (sh_yaml_str(y, mn, "modules", &pat, err) ||
        (jn && sh_yaml_int(y, jn, "joint", &joint, err)) ||
        gt_parse_action(y, n, &e, err))
        return -1;
    if (jn && joint < 0)
        return sh_err_set(err, y->file, sh_yaml_line(jn), "joint must be >= 0 "
                          "(fix: 0 for ATRON, 0 or 1 for M-TRAN)");
    return gt_assign(y, n, g, m, pat, joint, &e, err);
}

static int gt_parse_top(sh_yaml *y, gt_gait *g, const rb_model *m, sh_err *err)
{
    static const char *const keys[] = {"name", "description", "period", "seed",
                                       "entries", NULL};
    yaml_node_t *root = sh_yaml_root(y);
    if (sh_yaml_keys(y, root, keys, "the gait file", err))
        return -1;
    yaml_node_t *nn = sh_yaml_get(y, root, "name"), *pn = sh_yaml_get(y, root, "period"),
                *sn = sh_yaml_get(y, root, "seed"), *en = sh_yaml_get(y, root, "entries");
    const char *name = "";
    int seed = 1;
    if ((nn && sh_yaml_str(y, nn, "name", &name, err)) ||
        (sn && sh_yaml_int(y, sn, "seed", &seed, err)))
        return -1;
    snprintf(g->name, sizeof g->name, "%s", name);
    g->seed = (uint64_t)(unsigned)seed;
    g->period = 7.0;
    if (pn && sh_yaml_num(y, pn, "period", &g->period, err))
        return -1;
    if (g->period <= 0.01 || g->period > 3600)
        return sh_err_set(err, y->file, pn ? sh_yaml_line(pn) : 1, "period %g s "
                          "is out of range (fix: 0.01 to 3600 s)", g->period);
    if (!en)
        return sh_err_set(err, y->file, 1, "no 'entries' list (fix: add entries: "
                          "with at least one action)");
    if (sh_yaml_expect(y, en, YAML_SEQUENCE_NODE, "entries", err))
        return -1;
    for (int i = 0; i < sh_yaml_len(en); i++)
        if (gt_parse_entry(y, sh_yaml_at(y, en, i), g, m, err))
            return -1;
    return 0;
}

gt_gait *gt_gait_load(const char *file, const rb_model *m, sh_err *err)
{
    gt_gait *g = calloc(1, sizeof *g);
    if (!g) {
        sh_err_set(err, file, 0, "out of memory (fix: free memory)");
        return NULL;
    }
    g->n_mod = m->n_mod; /* default entry: hold the pose (position offset 0) */
    sh_yaml y;
    if (sh_yaml_load(&y, file, err)) {
        free(g);
        return NULL;
    }
    int rc = gt_parse_top(&y, g, m, err);
    sh_yaml_free(&y);
    if (rc) {
        free(g);
        return NULL;
    }
    return g;
}

void gt_gait_free(gt_gait *g)
{
    free(g);
}

void gt_run_init(gt_run *r, const gt_gait *g, uint64_t seed_override)
{
    memset(r, 0, sizeof *r);
    sh_rng_seed(&r->rng, seed_override ? seed_override : g->seed);
    r->period_index = -1;
}

/* New random choices at every period boundary, in fixed module/joint order
 * so a seed always gives the same sequence. */
static void gt_draw(const gt_gait *g, gt_run *r, const rb_model *m)
{
    for (int i = 0; i < g->n_mod; i++)
        for (int j = 0; j < mt_get(m->mod[i].type)->n_joint; j++) {
            const gt_entry *e = &g->entry[i][j];
            if (e->kind == GT_RANDOM_ACT || e->kind == GT_RANDOM_DEG)
                r->draw[i][j] = e->v[sh_rng_below(&r->rng, e->n)];
        }
}

static void gt_apply_one(const gt_entry *e, double draw, double pose,
                         double vmax, double phase, ph_world *w, int i, int j)
{
    switch (e->kind) {
    case GT_POSITION:
        ph_world_set_command(w, i, j, PH_MODE_POSITION, pose + e->value);
        break;
    case GT_VELOCITY:
        ph_world_set_command(w, i, j, PH_MODE_VELOCITY, e->value);
        break;
    case GT_TABLE: {
        int row = (int)(phase * e->n);
        ph_world_set_command(w, i, j, PH_MODE_POSITION,
                             pose + e->v[row < e->n ? row : e->n - 1]);
        break;
    }
    case GT_RANDOM_ACT:
        if ((gt_act)draw == GT_ACT_STOP)
            ph_world_set_command(w, i, j, PH_MODE_POSITION, pose);
        else
            ph_world_set_command(w, i, j, PH_MODE_VELOCITY,
                                 (gt_act)draw == GT_ACT_CW ? -vmax : vmax);
        break;
    case GT_RANDOM_DEG:
        ph_world_set_command(w, i, j, PH_MODE_POSITION, pose + draw);
        break;
    }
}

void gt_apply(const gt_gait *g, gt_run *r, ph_world *w, double t)
{
    const rb_model *m = ph_world_model(w);
    long k = (long)floor(t / g->period);
    if (k != r->period_index) {
        r->period_index = k;
        gt_draw(g, r, m);
    }
    double phase = t / g->period - (double)k;
    for (int i = 0; i < g->n_mod; i++) {
        const mt_type *ty = mt_get(m->mod[i].type);
        for (int j = 0; j < ty->n_joint; j++)
            gt_apply_one(&g->entry[i][j], r->draw[i][j], m->mod[i].pose[j],
                         ty->joint[j].max_vel, phase, w, i, j);
    }
}
