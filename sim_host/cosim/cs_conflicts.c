/* cs_conflicts: sequence events against the other events. */
#include "cosim/cs_conflicts.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Whether module `mod` is faulted when the events of `iteration` that come
 * before event `upto` in the file have been applied (events apply in file
 * order at their boundary). */
static int faulted_at(const cs_experiment *e, const char *mod, int iteration, int upto)
{
    int fault = -1;
    for (int k = 0; k < e->n_events; k++) {
        const cs_event *ev = &e->events[k];
        bool before = ev->iteration < iteration || (ev->iteration == iteration && k < upto);
        if (!before || strcmp(ev->module, mod) != 0)
            continue;
        if (ev->kind == CS_EV_FAULT)
            fault = k;
        else if (ev->kind == CS_EV_REACTIVATE)
            fault = -1;
    }
    return fault;
}

/* Event j against sequence event k, which starts first (or on the same
 * boundary, earlier in the file) and runs at least min_s. */
static int against(const cs_experiment *e, const rb_model *m, const rc_sequence *s, int k,
                   double min_s, int j, sh_err *err)
{
    const cs_event *seq = &e->events[k], *ev = &e->events[j];
    double gap = (ev->iteration - seq->iteration) * e->period;
    if (gap > 0 && gap >= min_s)
        return 0;
    int m_ev = ev->kind == CS_EV_FAULT ? rb_model_find(m, ev->module) : -1;
    char what[CS_NAME_MAX + 64];
    if (ev->kind == CS_EV_SEQUENCE || ev->kind == CS_EV_RECONFIGURE)
        snprintf(what, sizeof what, "%s", ev->kind == CS_EV_SEQUENCE ? "a second sequence"
                                                                     : "a reconfigure");
    else if (m_ev >= 0 && rc_sequence_drives(s, m_ev))
        snprintf(what, sizeof what, "a fault on %s (a module the sequence drives)", ev->module);
    else
        return 0;
    int free_from = seq->iteration + (int)fmax(1, ceil(min_s / e->period - 1e-9));
    return sh_err_set(err, e->file, ev->line, "%s at iteration %d, while the sequence of line %d "
                      "(iteration %d) still runs: it takes at least %.1f s, %.1f iterations of "
                      "%g s (fix: an iteration from %d on%s)", what, ev->iteration, seq->line,
                      seq->iteration, min_s, min_s / e->period, e->period, free_from,
                      ev->kind == CS_EV_FAULT ? ", or a module the sequence does not drive" : "");
}

/* A module the sequence drives, still faulted when it starts: the sequence
 * would move a module the experiment holds still. */
static int faulted_driven(const cs_experiment *e, const rb_model *m, const rc_sequence *s, int k,
                          sh_err *err)
{
    const cs_event *seq = &e->events[k];
    for (int i = 0; i < m->n_mod; i++) {
        int f = rc_sequence_drives(s, i) ? faulted_at(e, m->mod[i].name, seq->iteration, k) : -1;
        if (f >= 0)
            return sh_err_set(err, e->file, seq->line, "the sequence at iteration %d drives "
                              "module %s, which the fault of line %d still holds (fix: reactivate "
                              "%s by iteration %d, listed before the sequence, or fault a module the sequence does not "
                              "drive)", seq->iteration, m->mod[i].name, e->events[f].line,
                              m->mod[i].name, seq->iteration);
    }
    return 0;
}

int cs_conflicts_check(const cs_experiment *e, const rb_model *m, rc_sequence *const *seqs,
                       sh_err *err)
{
    for (int k = 0; k < e->n_events; k++) {
        if (!seqs[k])
            continue;
        const cs_event *seq = &e->events[k];
        double min_s = rc_sequence_min_s(seqs[k], m);
        double left = (e->iterations - seq->iteration) * e->period;
        if (left < min_s)
            return sh_err_set(err, e->file, seq->line, "the sequence at iteration %d cannot "
                              "finish: it takes at least %.1f s, and the run ends %g s after it "
                              "starts (fix: start it by iteration %d, or run more iterations)",
                              seq->iteration, min_s, left,
                              e->iterations - (int)ceil(min_s / e->period - 1e-9));
        if (faulted_driven(e, m, seqs[k], k, err))
            return -1;
        for (int j = 0; j < e->n_events; j++) {
            const cs_event *ev = &e->events[j];
            bool after = ev->iteration > seq->iteration || (ev->iteration == seq->iteration && j > k);
            if (after && against(e, m, seqs[k], k, min_s, j, err))
                return -1;
        }
    }
    return 0;
}
