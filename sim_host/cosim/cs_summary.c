/* cs_summary: a run's summary.json (robot, FMU, seed, profile, outcome, the
 * velocity of every iteration, falls and reconfigurations), through
 * jansson, so any path or GUID is escaped. */
#include "cosim/cs_run_internal.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>

#include <jansson.h>

/* As summary.json, the END event and the command line name them. */
const char *cs_outcome_name(cs_outcome o)
{
    static const char *const names[] = {"completed", "fell", "physics_failure", "interrupted"};
    return names[o];
}

/* A string the summary cannot hold (jansson takes UTF-8 only) is refused
 * before the run, not after it. */
int cs_summary_strings_ok(const cs_trial *r, sh_err *err)
{
    const char *s[] = {r->exp->robot, r->exp->fmu, r->exp->file, fi_fmu_guid(r->fmu)};
    const char *what[] = {"the robot path", "the FMU path", "the experiment path", "the FMU's GUID"};
    for (int i = 0; i < 4; i++) {
        json_t *j = json_string(s[i]);
        if (!j)
            return sh_err_set(err, r->exp->file, 0, "%s is not valid UTF-8, so summary.json "
                              "cannot hold it (fix: rename the file, or correct the FMU)", what[i]);
        json_decref(j);
    }
    return 0;
}

/* How each reconfiguration sequence ended: done, failed, or still running
 * when the run ended. */
static json_t *reconfs_json(const cs_trial *r)
{
    static const char *const ends[] = {"running", "running", "done", "failed"};
    json_t *a = json_array();
    for (int i = 0; a && i < r->n_reconf; i++) {
        /* one still running when the run ended: the time it had */
        double s = r->reconfs[i].end == RC_RUNNING
                       ? round(rc_exec_elapsed(&r->reconf, r->world) * 1e3) / 1e3
                       : r->reconfs[i].duration_s;
        if (json_array_append_new(a, json_pack("{s:i, s:s, s:f}", "iteration", r->reconfs[i].iteration,
                                               "outcome", ends[r->reconfs[i].end], "duration_s", s))) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

static const char *stop_name(cs_stop s)
{
    return s == CS_STOP_TILT ? "true" : s == CS_STOP_AUTHORS ? "authors" : "false";
}

/* summary.json through jansson, so any path or GUID is escaped. */
static json_t *summary_json(const cs_trial *r, const cs_opts *o, const cs_result *res)
{
    json_t *v = json_array();
    for (int i = 0; v && i < res->iterations; i++)
        json_array_append_new(v, json_real(r->velocity[i]));
    json_t *j = json_pack("{s:s, s:s, s:s, s:s, s:I, s:s, s:f, s:f, s:s, s:i, s:i, s:i, s:s}",
                          "robot", r->robot_rec.path, "fmu", r->fmu_rec,
                          "guid", fi_fmu_guid(r->fmu), "experiment", r->exp_rec.path,
                          "seed", (json_int_t)o->seed, "profile", r->profile->name,
                          "period_s", r->exp->period, "comm_step_s", r->exp->comm_step,
                          "outcome", cs_outcome_name(res->outcome), "iterations", res->iterations,
                          "failed_modules", res->failed_modules,
                          "physics_glitches", res->physics_glitches,
                          "stop_on_fall", stop_name(r->exp->stop_on_fall));
    if (!j || !v || cs_falls_summary(&r->falls, r->now_us, j)) {
        json_decref(j);
        json_decref(v);
        return NULL;
    }
    if (json_object_set_new(j, "reconfigurations", reconfs_json(r)) ||
        json_object_set_new(j, "velocity_mps", v)) {
        json_decref(j);
        return NULL;
    }
    return j;
}

int cs_summary_write(const cs_trial *r, const cs_opts *o, const cs_result *res, sh_err *err)
{
    char part[CS_PATH_MAX + 64];
    snprintf(part, sizeof part, "%s.part", r->folder.summary_path);
    json_t *j = summary_json(r, o, res);
    FILE *f = j ? fopen(part, "w") : NULL;
    if (!f) {
        json_decref(j);
        return sh_err_set(err, r->folder.summary_path, 0, "cannot write the summary");
    }
    bool ok = json_dumpf(j, f, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) == 0 && fputc('\n', f) != EOF;
    json_decref(j);
    ok = fflush(f) == 0 && !ferror(f) && ok;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(part, r->folder.summary_path) != 0) {
        unlink(part);
        return sh_err_set(err, r->folder.summary_path, 0, "the summary could not be written (disk full?)");
    }
    return 0;
}
