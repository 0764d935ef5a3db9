/* rb_check: validation of a placed robot before anything is built:
 * connections (gender, distance, alignment, reuse), overlapping modules and
 * a robot in one piece. Pose limits are checked while parsing. It runs
 * while the model is still being compiled, so it may order link ends. */
#include "robot/rb_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>

#include "common/sh_math.h"

static const char *rb_cname(const rb_model *m, int mod, int con, char *buf,
                            size_t n)
{
    snprintf(buf, n, "%s.%d", m->mod[mod].name, con);
    return buf;
}

/* Puts the male end first so worlds and the connection graph can rely on it. */
static int rb_check_gender(rb_model *m, rb_link *l, sh_err *err)
{
    char a[48], b[48];
    int ma = mt_get(m->mod[l->mod[0]].type)->conn[l->con[0]].male;
    int mb = mt_get(m->mod[l->mod[1]].type)->conn[l->con[1]].male;
    rb_cname(m, l->mod[0], l->con[0], a, sizeof a);
    rb_cname(m, l->mod[1], l->con[1], b, sizeof b);
    if (l->mod[0] == l->mod[1])
        return sh_err_set(err, m->file, l->line,
                          "connection %s - %s joins a module to itself (fix: "
                          "connect two different modules)", a, b);
    if (ma == mb)
        return sh_err_set(err, m->file, l->line,
                          "connection %s - %s joins two %s connectors (fix: "
                          "connect a male (even ATRON index, M-TRAN 0-2) to a "
                          "female one)", a, b, ma ? "male" : "female");
    if (!ma) {
        int t = l->mod[0]; l->mod[0] = l->mod[1]; l->mod[1] = t;
        t = l->con[0]; l->con[0] = l->con[1]; l->con[1] = t;
    }
    return 0;
}

/* Connector j of module mb meets connector i of ma: opposite genders, within
 * RB_LINK_TOL, facing. */
static bool rb_meets(const rb_model *m, int ma, int i, int mb, int j)
{
    double pa[3], pb[3], na[3], nb[3];
    if (mt_get(m->mod[ma].type)->conn[i].male == mt_get(m->mod[mb].type)->conn[j].male)
        return false;
    rb_model_conn_world(m, ma, i, pa, na);
    rb_model_conn_world(m, mb, j, pb, nb);
    return sh_v3_dist(pa, pb) <= RB_LINK_TOL && -sh_v3_dot(na, nb) >= cos(MT_ALIGN_MAX_ANGLE);
}

/* What does meet, for the message of a link whose ends are apart: the
 * connector facing one of the named ends, else any facing pair of the two
 * modules, else that they are no neighbours. */
static void rb_facing(const rb_model *m, const rb_link *l, char *out, size_t n)
{
    char a[48], b[48];
    int m0 = l->mod[0], m1 = l->mod[1];
    int n0 = mt_get(m->mod[m0].type)->n_conn, n1 = mt_get(m->mod[m1].type)->n_conn;
    for (int end = 0; end < 2; end++) {
        int fixed = l->mod[end], c = l->con[end], other = l->mod[1 - end];
        for (int j = 0; j < (end ? n0 : n1); j++)
            if (rb_meets(m, fixed, c, other, j)) {
                snprintf(out, n, "; %s faces %s (fix: connect %s to %s, or check the two modules' "
                         "pos/rot)", rb_cname(m, other, j, a, sizeof a),
                         rb_cname(m, fixed, c, b, sizeof b), b, a);
                return;
            }
    }
    for (int i = 0; i < n0; i++)
        for (int j = 0; j < n1; j++)
            if (rb_meets(m, m0, i, m1, j)) {
                snprintf(out, n, "; %s and %s face each other there (fix: connect them, or check "
                         "the two modules' pos/rot)", rb_cname(m, m0, i, a, sizeof a),
                         rb_cname(m, m1, j, b, sizeof b));
                return;
            }
    snprintf(out, n, "; no connector of %s faces one of %s: they are not neighbours (fix: check "
             "the two modules' pos/rot; robots/README.md, \"ATRON connectors\", says which way "
             "each connector faces)", m->mod[m0].name, m->mod[m1].name);
}

static int rb_check_geometry(const rb_model *m, const rb_link *l, sh_err *err)
{
    double pa[3], pb[3], na[3], nb[3];
    char a[48], b[48];
    rb_model_conn_world(m, l->mod[0], l->con[0], pa, na);
    rb_model_conn_world(m, l->mod[1], l->con[1], pb, nb);
    rb_cname(m, l->mod[0], l->con[0], a, sizeof a);
    rb_cname(m, l->mod[1], l->con[1], b, sizeof b);
    double d = sh_v3_dist(pa, pb);
    if (d > RB_LINK_TOL) {
        char hint[320];
        rb_facing(m, l, hint, sizeof hint);
        return sh_err_set(err, m->file, l->line, "connectors %s and %s are %.1f mm apart, more "
                          "than %.0f mm%s", a, b, d * 1000.0, RB_LINK_TOL * 1000.0, hint);
    }
    double c = -sh_v3_dot(na, nb);
    if (c < cos(MT_ALIGN_MAX_ANGLE))
        return sh_err_set(err, m->file, l->line,
                          "connectors %s and %s do not face each other (%.0f "
                          "deg off) (fix: rotate one module so they face)", a,
                          b, acos(sh_clamp(c, -1, 1)) * 180.0 / SH_PI);
    return 0;
}

static int rb_check_links(rb_model *m, sh_err *err)
{
    for (int i = 0; i < m->n_link; i++) {
        rb_link *l = &m->link[i];
        if (rb_check_gender(m, l, err) || rb_check_geometry(m, l, err))
            return -1;
        for (int j = 0; j < i; j++)
            for (int k = 0; k < 2; k++)
                for (int q = 0; q < 2; q++)
                    if (m->link[j].mod[q] == l->mod[k] &&
                        m->link[j].con[q] == l->con[k]) {
                        char a[48];
                        return sh_err_set(err, m->file, l->line,
                                          "connector %s is already used on "
                                          "line %d (fix: a connector holds one "
                                          "connection)",
                                          rb_cname(m, l->mod[k], l->con[k], a,
                                                   sizeof a),
                                          m->link[j].line);
                    }
    }
    return 0;
}

static int rb_check_overlap(const rb_model *m, sh_err *err)
{
    for (int a = 0; a < m->n_mod; a++)
        for (int b = a + 1; b < m->n_mod; b++) {
            if (sh_v3_dist(m->mod[a].pos, m->mod[b].pos) > 0.2)
                continue; /* bounding spheres (r < 0.1 m) cannot touch */
            double d = rb_overlap_depth(m, a, b);
            if (d > RB_OVERLAP_TOL)
                return sh_err_set(err, m->file, m->mod[b].line,
                                  "modules '%s' (line %d) and '%s' overlap by "
                                  "%.1f mm (fix: move one of them; ATRON "
                                  "neighbours sit one lattice diagonal apart)",
                                  m->mod[a].name, m->mod[a].line,
                                  m->mod[b].name, d * 1000.0);
        }
    return 0;
}

static int rb_check_connected(const rb_model *m, sh_err *err)
{
    int seen[RB_MAX_MODULES] = {0}, queue[RB_MAX_MODULES], head = 0, tail = 0;
    seen[0] = 1;
    queue[tail++] = 0;
    while (head < tail) {
        int cur = queue[head++];
        for (int i = 0; i < m->n_link; i++)
            for (int k = 0; k < 2; k++) {
                int other = m->link[i].mod[1 - k];
                if (m->link[i].mod[k] == cur && !seen[other]) {
                    seen[other] = 1;
                    queue[tail++] = other;
                }
            }
    }
    for (int i = 0; i < m->n_mod; i++)
        if (!seen[i])
            return sh_err_set(err, m->file, m->mod[i].line,
                              "module '%s' is not connected to module '%s' "
                              "(fix: add a connection so the robot is one "
                              "piece)", m->mod[i].name, m->mod[0].name);
    return 0;
}

int rb_check(rb_model *m, sh_err *err)
{
    if (rb_check_links(m, err) || rb_check_overlap(m, err) ||
        rb_check_connected(m, err))
        return -1;
    return 0;
}
