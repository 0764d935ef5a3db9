/* cs_falls: the authors' fall test and the upside-down watch (cs_falls.h). */
#include "cosim/cs_falls.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "common/sh_math.h"
#include "gaitlearn_event_t.h"

void cs_falls_init(cs_falls *f, const rb_model *m)
{
    memset(f, 0, sizeof *f);
    f->rule = m->falls;
    if (f->rule.kind != RB_FALL_NONE)
        snprintf(f->module, sizeof f->module, "%s", m->mod[f->rule.mod].name);
    f->next_sample_us = llround(f->rule.every * 1e6);
    f->fell_us = f->tilt_fell_us = f->over_since_us = -1;
    for (int i = 0; i < m->n_mod; i++) {
        const mt_type *t = mt_get(m->mod[i].type);
        for (int j = 0; j < t->n_joint; j++)
            f->endless |= !t->joint[j].limited;
    }
}

int cs_falls_ours(const cs_falls *f, int health)
{
    return f->endless ? f->upside : (health & PH_HEALTH_FALLEN) != 0;
}

/* jME's Quaternion.toAngles()[0] (bank, about x, of R = Ry Rz Rx) of a
 * rotation matrix, with jME's 0 at the poles of the attitude angle. Our
 * M-TRAN module frame is USSR's (robots/gen_robots.py), so part 0 (the
 * first block, USSR's component 0) turns as USSR's module node does. */
static double jme_bank(const double R[9])
{
    if (fabs(R[3]) > 0.998)
        return 0;
    return atan2(-R[5], R[4]);
}

static int authors_sample(const cs_falls *f, const ph_world *w)
{
    double pos[3], R[9];
    ph_world_part_pose(w, f->rule.mod, 0, pos, R);
    return f->rule.kind == RB_FALL_BELOW ? pos[1] < f->rule.value : jme_bank(R) > f->rule.value;
}

static int watch_authors(cs_falls *f, const ph_world *w, cs_bus *bus, int64_t now_us)
{
    if (f->rule.kind == RB_FALL_NONE || now_us < f->next_sample_us)
        return 0;
    f->next_sample_us += llround(f->rule.every * 1e6);
    if (!authors_sample(f, w))
        return 0;
    char detail[128];
    if (++f->count == 1) {
        snprintf(detail, sizeof detail, "the authors' fall test counts %s: 1", f->module);
        cs_bus_event(bus, now_us, GAITLEARN_EVENT_T_AUTHORS_FALL, f->rule.mod, detail);
    }
    if (f->count <= f->rule.more_than || f->fell_us >= 0)
        return 0;
    f->fell_us = now_us;
    snprintf(detail, sizeof detail, "the authors' fall test: fell (%s counted %d times, more "
             "than %d)", f->module, f->count, f->rule.more_than);
    cs_bus_event(bus, now_us, GAITLEARN_EVENT_T_AUTHORS_FALL, f->rule.mod, detail);
    return 1;
}

/* A change of side counts once the tilt has been on the new side for the
 * hold: over_since_us is when it crossed. */
static void watch_upside(cs_falls *f, const ph_world *w, cs_bus *bus, int64_t now_us)
{
    double tilt = ph_world_up_tilt(w);
    f->max_tilt = tilt > f->max_tilt ? tilt : f->max_tilt;
    int over = tilt > CS_UPSIDE_DEG * SH_PI / 180;
    if (over == f->upside) {
        f->over_since_us = -1;
        return;
    }
    if (f->over_since_us < 0)
        f->over_since_us = now_us;
    if (now_us - f->over_since_us < llround(CS_UPSIDE_HOLD_S * 1e6))
        return;
    char detail[128];
    if (over) {
        f->upside = 1;
        f->upside_from_us = f->over_since_us;
        f->episodes++;
        snprintf(detail, sizeof detail, "upside down since %.2f s (up axis %.0f deg from vertical)",
                 f->over_since_us * 1e-6, tilt * 180 / SH_PI);
        cs_bus_event(bus, now_us, GAITLEARN_EVENT_T_UPSIDE_DOWN, -1, detail);
    } else {
        f->upside = 0;
        f->upside_us += f->over_since_us - f->upside_from_us;
        snprintf(detail, sizeof detail, "upright again since %.2f s, after %.2f s upside down",
                 f->over_since_us * 1e-6, (f->over_since_us - f->upside_from_us) * 1e-6);
        cs_bus_event(bus, now_us, GAITLEARN_EVENT_T_UPRIGHT, -1, detail);
    }
    f->over_since_us = -1;
}

int cs_falls_watch(cs_falls *f, const ph_world *w, int health, cs_bus *bus, int64_t now_us,
                   int log_tilt_fall)
{
    if ((health & PH_HEALTH_FALLEN) && f->tilt_fell_us < 0) {
        f->tilt_fell_us = now_us;
        if (log_tilt_fall)
            cs_bus_event(bus, now_us, GAITLEARN_EVENT_T_FALL, -1,
                         "the robot fell over (tilt test; the trial goes on)");
    }
    watch_upside(f, w, bus, now_us);
    return watch_authors(f, w, bus, now_us);
}

static json_t *json_time(int64_t us)
{
    return us < 0 ? json_null() : json_real(us * 1e-6);
}

int cs_falls_summary(const cs_falls *f, int64_t end_us, json_t *obj)
{
    static const char *const kinds[] = {"none", "below_m", "bank_above_deg"};
    double v = f->rule.kind == RB_FALL_BANK_ABOVE ? f->rule.value * 180 / SH_PI : f->rule.value;
    bool none = f->rule.kind == RB_FALL_NONE;
    json_t *test = none ? json_pack("{s:s}", "kind", kinds[f->rule.kind])
                        : json_pack("{s:s, s:s, s:f, s:f, s:i}", "kind", kinds[f->rule.kind],
                                    "module", f->module, "value", v, "every_s", f->rule.every,
                                    "more_than", f->rule.more_than);
    int64_t open = f->upside ? end_us - f->upside_from_us : 0;
    int rc = json_object_set_new(obj, "authors_fall_test", test);
    rc |= json_object_set_new(obj, "authors_fall_count", none ? json_null() : json_integer(f->count));
    rc |= json_object_set_new(obj, "authors_fell", none ? json_null() : json_boolean(f->fell_us >= 0));
    rc |= json_object_set_new(obj, "authors_fell_at_s", json_time(f->fell_us));
    rc |= json_object_set_new(obj, "tilt_fell_at_s", json_time(f->tilt_fell_us));
    rc |= json_object_set_new(obj, "upside_down_s", json_real((f->upside_us + open) * 1e-6));
    rc |= json_object_set_new(obj, "upside_down_episodes", json_integer(f->episodes));
    rc |= json_object_set_new(obj, "max_up_tilt_deg", json_real(f->max_tilt * 180 / SH_PI));
    return rc ? -1 : 0;
}
