/* ph_profile: reads and checks the profile file (physics/profiles.yaml,
 * its format described at its top); the built-in one is compiled in
 * (ph_profile_text.S) and parsed once. */
#include "physics/ph_profile.h"

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/sh_yaml.h"

#define PH_PROFILE_FILE "sim_host/physics/profiles.yaml"
extern const char ph_profile_text[]; /* ph_profile_text.S: the file, NUL-ended */

typedef enum { F_REAL, F_INT, F_BOOL, F_TYPES, F_WORD } ph_kind;

typedef struct {
    const char *key;
    ph_kind kind;
    size_t off;
    double lo, hi;            /* F_REAL, F_INT, F_TYPES */
    const char *const *words; /* F_WORD: the word's index is stored */
} ph_field;

static const char *const ph_robots[] = {"atron", "mtran", NULL};
static const char *const ph_solvers[] = {"quickstep", "exact", NULL};
static const char *const ph_hemispheres[] = {"hull", "trimesh", NULL};
static const char *const ph_latches[] = {"merged", "fixed", NULL};
static const char *const ph_spaces[] = {"hash", "sap", "simple", "spheres", NULL}; /* ph_space_kind */

#define OFF(f) offsetof(ph_profile, f)
#define FIELD_REAL(k, f, lo, hi) {k, F_REAL, OFF(f), lo, hi, NULL}
#define FIELD_WORD(k, f, w) {k, F_WORD, OFF(f), 0, 0, w}
#define FIELD_BOOL(k, f) {k, F_BOOL, OFF(f), 0, 0, NULL}

static const ph_field ph_fields[] = {
    FIELD_WORD("robots", mtran, ph_robots),
    FIELD_REAL("dt", dt, 1e-5, 0.1),
    FIELD_REAL("gravity", gravity, 0, 100),
    FIELD_REAL("erp", erp, 0, 1),
    FIELD_REAL("cfm", cfm, 0, 1),
    FIELD_REAL("joint_cfm", joint_cfm, 0, 1),
    FIELD_WORD("solver", exact_solver, ph_solvers),
    {"iterations", F_INT, OFF(iterations), 1, 1000, NULL},
    FIELD_WORD("hemispheres", dome_trimesh, ph_hemispheres),
    FIELD_WORD("latches", fixed_joints, ph_latches),
    FIELD_REAL("surface_layer", surface_layer, 0, 0.1),
    FIELD_REAL("linear_damping", linear_damping, 0.001, 1),
    {"mu_ground", F_TYPES, OFF(mu_ground), 0, 1000, NULL},
    FIELD_REAL("mu_module", mu_module, 0, 1000),
    {"max_contacts", F_INT, OFF(max_contacts), 1, PH_CONTACT_CAP, NULL},
    FIELD_BOOL("contact_spread", contact_spread),
    FIELD_WORD("space", space, ph_spaces),
    FIELD_REAL("explode_speed", explode_speed, 0.1, 10000),
    {"guard_torque", F_TYPES, OFF(guard_torque), 0, 1000, NULL},
    FIELD_BOOL("bang_bang", bang_bang),
    FIELD_BOOL("box_inertia", box_inertia),
    FIELD_BOOL("mtran_masses", mtran_masses),
};
#define PH_N_FIELDS ((int)(sizeof ph_fields / sizeof ph_fields[0]))
#define PH_ALL_SET ((UINT32_C(1) << PH_N_FIELDS) - 1)

/* A base or profile while the file is read: its fields and which are set. */
typedef struct {
    char name[PH_PROFILE_NAME_MAX];
    ph_profile p;
    uint32_t set;
    int line;
} ph_entry;

typedef struct {
    sh_yaml *y;
    ph_entry e[2 * PH_MAX_PROFILES];
    int n;
} ph_reader;

static int ph_word(sh_yaml *y, yaml_node_t *n, const ph_field *f, const char *what, int *out,
                   sh_err *err)
{
    const char *s;
    if (sh_yaml_str(y, n, what, &s, err))
        return -1;
    char list[128] = "";
    for (int i = 0; f->words[i]; i++) {
        if (strcmp(s, f->words[i]) == 0) {
            *out = i;
            return 0;
        }
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, f->words[i], sizeof list - strlen(list) - 1);
    }
    return sh_err_set(err, y->file, sh_yaml_line(n), "%s: '%s' is not one of %s (fix: use one "
                      "of them)", what, s, list);
}

static int ph_bool(sh_yaml *y, yaml_node_t *n, const char *what, int *out, sh_err *err)
{
    const char *s;
    if (sh_yaml_str(y, n, what, &s, err))
        return -1;
    if (strcmp(s, "true") && strcmp(s, "false"))
        return sh_err_set(err, y->file, sh_yaml_line(n), "%s: '%s' is not true or false (fix: "
                          "write true or false)", what, s);
    *out = s[0] == 't';
    return 0;
}

static int ph_range(sh_yaml *y, yaml_node_t *n, const char *what, double v, const ph_field *f,
                    sh_err *err)
{
    if (v >= f->lo && v <= f->hi)
        return 0;
    return sh_err_set(err, y->file, sh_yaml_line(n), "%s is %g, outside %g to %g (fix: a value "
                      "in that range)", what, v, f->lo, f->hi);
}

/* The module types' names, NULL-ended: the keys of per-type values. */
static void ph_type_names(const char *names[MT_COUNT + 1])
{
    for (int t = 0; t < MT_COUNT; t++)
        names[t] = mt_get((mt_id)t)->name;
    names[MT_COUNT] = NULL;
}

/* A value per module type: a mapping with every type's name. */
static int ph_types(sh_yaml *y, yaml_node_t *n, const ph_field *f, const char *what,
                    double *out, sh_err *err)
{
    const char *allowed[MT_COUNT + 1];
    ph_type_names(allowed);
    if (sh_yaml_expect(y, n, YAML_MAPPING_NODE, what, err) ||
        sh_yaml_keys(y, n, allowed, what, err))
        return -1;
    for (int t = 0; t < MT_COUNT; t++) {
        char w[200];
        snprintf(w, sizeof w, "%s.%s", what, allowed[t]);
        yaml_node_t *v = sh_yaml_get(y, n, allowed[t]);
        if (!v)
            return sh_err_set(err, y->file, sh_yaml_line(n), "%s is missing (fix: give every "
                              "module type: atron, atron-limited, mtran)", w);
        if (sh_yaml_num(y, v, w, &out[t], err) || ph_range(y, v, w, out[t], f, err))
            return -1;
    }
    return 0;
}

static int ph_field_read(sh_yaml *y, yaml_node_t *n, const ph_field *f, const char *owner,
                         ph_profile *p, sh_err *err)
{
    char what[160];
    snprintf(what, sizeof what, "%s: %s", owner, f->key);
    char *at = (char *)p + f->off;
    double v;
    switch (f->kind) {
    case F_REAL:
        if (sh_yaml_num(y, n, what, &v, err) || ph_range(y, n, what, v, f, err))
            return -1;
        *(double *)at = v;
        return 0;
    case F_INT: {
        int i;
        if (sh_yaml_int(y, n, what, &i, err) || ph_range(y, n, what, i, f, err))
            return -1;
        *(int *)at = i;
        return 0;
    }
    case F_BOOL:
        return ph_bool(y, n, what, (int *)at, err);
    case F_WORD:
        return ph_word(y, n, f, what, (int *)at, err);
    case F_TYPES:
        return ph_types(y, n, f, what, (double *)at, err);
    }
    return -1;
}

static const ph_entry *ph_entry_find(const ph_reader *r, const char *name)
{
    for (int i = 0; i < r->n; i++)
        if (strcmp(r->e[i].name, name) == 0)
            return &r->e[i];
    return NULL;
}

/* One base or profile: `from` first, then its own fields. */
static int ph_entry_read(ph_reader *r, yaml_node_t *kn, yaml_node_t *vn, const char *kind,
                         sh_err *err)
{
    sh_yaml *y = r->y;
    const char *name, *from;
    if (sh_yaml_str(y, kn, kind, &name, err))
        return -1;
    if (strlen(name) == 0 || strlen(name) >= PH_PROFILE_NAME_MAX)
        return sh_err_set(err, y->file, sh_yaml_line(kn), "%s name '%s' must have 1 to %d "
                          "characters (fix: shorten it)", kind, name, PH_PROFILE_NAME_MAX - 1);
    if (ph_entry_find(r, name))
        return sh_err_set(err, y->file, sh_yaml_line(kn), "%s '%s' is defined twice (fix: "
                          "rename one)", kind, name);
    if (r->n == (int)(sizeof r->e / sizeof r->e[0]))
        return sh_err_set(err, y->file, sh_yaml_line(kn), "more than %d bases and profiles "
                          "(fix: merge some)", r->n);
    char owner[PH_PROFILE_NAME_MAX + 16];
    snprintf(owner, sizeof owner, "%s %s", kind, name);
    const char *keys[PH_N_FIELDS + 2] = {"from"};
    for (int i = 0; i < PH_N_FIELDS; i++)
        keys[i + 1] = ph_fields[i].key;
    if (sh_yaml_expect(y, vn, YAML_MAPPING_NODE, owner, err) ||
        sh_yaml_keys(y, vn, keys, owner, err))
        return -1;
    ph_entry *e = &r->e[r->n];
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", name);
    e->line = sh_yaml_line(kn);
    yaml_node_t *fn = sh_yaml_get(y, vn, "from");
    if (fn) {
        if (sh_yaml_str(y, fn, owner, &from, err))
            return -1;
        const ph_entry *base = ph_entry_find(r, from);
        if (!base)
            return sh_err_set(err, y->file, sh_yaml_line(fn), "%s: from '%s', which is not "
                              "defined above it (fix: name a base or an earlier profile)", owner,
                              from);
        e->p = base->p;
        e->set = base->set;
    }
    for (int i = 0; i < PH_N_FIELDS; i++) {
        yaml_node_t *v = sh_yaml_get(y, vn, ph_fields[i].key);
        if (!v)
            continue;
        if (ph_field_read(y, v, &ph_fields[i], owner, &e->p, err))
            return -1;
        e->set |= UINT32_C(1) << i;
    }
    r->n++;
    return 0;
}

static int ph_section(ph_reader *r, const char *key, int required, sh_err *err)
{
    sh_yaml *y = r->y;
    yaml_node_t *sec = sh_yaml_get(y, sh_yaml_root(y), key);
    if (!sec)
        return required ? sh_err_set(err, y->file, 1, "no '%s' mapping (fix: add one)", key) : 0;
    if (sh_yaml_expect(y, sec, YAML_MAPPING_NODE, key, err))
        return -1;
    const char *kind = strcmp(key, "bases") == 0 ? "base" : "profile";
    for (yaml_node_pair_t *p = sec->data.mapping.pairs.start; p < sec->data.mapping.pairs.top;
         p++)
        if (ph_entry_read(r, yaml_document_get_node(&y->doc, p->key),
                          yaml_document_get_node(&y->doc, p->value), kind, err))
            return -1;
    return 0;
}

/* Copies a finished profile into the set; every field must be set. */
static int ph_publish(ph_profile_set *set, const ph_entry *e, sh_err *err, const char *file)
{
    if (e->set != PH_ALL_SET) {
        int i = 0;
        while (e->set & (UINT32_C(1) << i))
            i++;
        return sh_err_set(err, file, e->line, "profile %s: %s is not set (fix: set it, or start "
                          "from a base that does)", e->name, ph_fields[i].key);
    }
    /* ODE's trimesh colliders read the geom's AABB, which only a space keeps. */
    if (e->p.space == PH_SPACE_SPHERES && e->p.dome_trimesh)
        return sh_err_set(err, file, e->line, "profile %s: space spheres needs hemispheres: hull "
                          "(fix: use a space of ODE's, or hull hemispheres)", e->name);
    if (set->n == PH_MAX_PROFILES)
        return sh_err_set(err, file, e->line, "more than %d profiles (fix: remove some)",
                          PH_MAX_PROFILES);
    int k = set->n++;
    snprintf(set->name[k], sizeof set->name[k], "%s", e->name);
    set->prof[k] = e->p;
    set->prof[k].name = set->name[k];
    size_t len = strlen(set->names);
    snprintf(set->names + len, sizeof set->names - len, "%s%s", k ? ", " : "", e->name);
    return 0;
}

static int ph_index(const ph_profile_set *set, const char *name)
{
    for (int i = 0; i < set->n; i++)
        if (strcmp(set->name[i], name) == 0)
            return i;
    return -1;
}

static int ph_defaults(sh_yaml *y, ph_profile_set *set, sh_err *err)
{
    yaml_node_t *d = sh_yaml_get(y, sh_yaml_root(y), "defaults");
    if (!d)
        return sh_err_set(err, y->file, 1, "no 'defaults' mapping (fix: name the default "
                          "profile of each module type)");
    const char *allowed[MT_COUNT + 1];
    ph_type_names(allowed);
    if (sh_yaml_expect(y, d, YAML_MAPPING_NODE, "defaults", err) ||
        sh_yaml_keys(y, d, allowed, "defaults", err))
        return -1;
    for (int t = 0; t < MT_COUNT; t++) {
        yaml_node_t *v = sh_yaml_get(y, d, allowed[t]);
        const char *name;
        if (!v)
            return sh_err_set(err, y->file, sh_yaml_line(d), "defaults: %s is missing (fix: "
                              "name its profile)", allowed[t]);
        if (sh_yaml_str(y, v, "defaults", &name, err))
            return -1;
        int i = ph_index(set, name);
        if (i < 0)
            return sh_err_set(err, y->file, sh_yaml_line(v), "defaults: %s is '%s', which is "
                              "not a profile (fix: name one under profiles)", allowed[t], name);
        if (!ph_profile_fits(&set->prof[i], (mt_id)t))
            return sh_err_set(err, y->file, sh_yaml_line(v), "defaults: %s is '%s', a profile "
                              "made for other robots (fix: name one whose robots fit)",
                              allowed[t], name);
        set->def[t] = i;
    }
    return 0;
}

int ph_profile_set_parse(ph_profile_set *set, const char *file, const char *text, sh_err *err)
{
    static const char *const top[] = {"bases", "profiles", "defaults", NULL};
    memset(set, 0, sizeof *set);
    sh_yaml y;
    if (sh_yaml_load_text(&y, file, text, err))
        return -1;
    ph_reader *r = calloc(1, sizeof *r);
    int rc = -1;
    if (!r) {
        sh_err_set(err, file, 0, "out of memory");
        goto out;
    }
    r->y = &y;
    if (sh_yaml_keys(&y, sh_yaml_root(&y), top, "the profile file", err) ||
        ph_section(r, "bases", 0, err))
        goto out;
    int first_profile = r->n;
    if (ph_section(r, "profiles", 1, err))
        goto out;
    for (int i = first_profile; i < r->n; i++)
        if (ph_publish(set, &r->e[i], err, file))
            goto out;
    rc = ph_defaults(&y, set, err);
out:
    free(r);
    sh_yaml_free(&y);
    return rc;
}

/* ---- the built-in profiles ------------------------------------------------ */

static ph_profile_set ph_builtin; /* written once, under ph_once */
static pthread_once_t ph_once = PTHREAD_ONCE_INIT;

static void ph_builtin_load(void)
{
    sh_err err;
    if (ph_profile_set_parse(&ph_builtin, PH_PROFILE_FILE, ph_profile_text, &err) == 0)
        return;
    fprintf(stderr, "sim_host: internal error: the built-in physics profiles do not parse: %s "
            "(fix: correct %s and rebuild)\n", err.msg, PH_PROFILE_FILE);
    exit(70);
}

static const ph_profile_set *ph_set(void)
{
    pthread_once(&ph_once, ph_builtin_load);
    return &ph_builtin;
}

const ph_profile *ph_profile_find(const char *name)
{
    int i = ph_index(ph_set(), name);
    return i < 0 ? NULL : &ph_builtin.prof[i];
}

const char *ph_profile_names(void) { return ph_set()->names; }

/* The paper's experiments run USSR as the authors ran it (measurements and
 * the reasons: sim_host/README.md, "USSR as it ran"). */
const ph_profile *ph_profile_default(mt_id type)
{
    return &ph_set()->prof[ph_builtin.def[type]];
}

int ph_profile_fits(const ph_profile *p, mt_id type)
{
    return p->mtran == (type == MT_MTRAN);
}

const ph_profile *ph_profile_choose(const char *name, mt_id type, const char *robot,
                                    const char *key, const char *file, int line, sh_err *err)
{
    if (!name || !name[0])
        return ph_profile_default(type);
    const ph_profile *p = ph_profile_find(name);
    if (!p) {
        sh_err_set(err, file, line, "unknown physics profile \"%s\" (fix: use one of %s)", name,
                   ph_profile_names());
        return NULL;
    }
    if (!ph_profile_fits(p, type)) {
        /* as the user wrote it: "--profile X", or the experiment's "profile: X" */
        const char *said = strcmp(key, "profile") == 0 ? "physics profile" : key;
        sh_err_set(err, file, line, "%s %s is made for %s robots, but %s is made of %s modules "
                   "(fix: use a profile for them, e.g. %s, or leave %s out)", said, p->name,
                   p->mtran ? "M-TRAN" : "ATRON", robot, mt_get(type)->name,
                   ph_profile_default(type)->name, key);
        return NULL;
    }
    return p;
}
