"""From trial records to one sweep's results (results.json): every group's
trials, final velocities and velocity series (records.py), and the
experiment's own numbers (experiments/<name>.py)."""
from __future__ import annotations

from pathlib import Path

from .experiments import ALL
from .records import final_velocity, mean_std, per_iteration, series, trial_row


def group_result(g, n_iter: int) -> dict:
    records, complete = g.selected()
    fin = [final_velocity(r["velocity_mps"]) for r in records if r["outcome"] == "completed"]
    mean, std = mean_std(fin)
    period = records[0]["period_s"] if records else None
    out = {
        "condition": g.cond.label, "robot": Path(g.robot).stem, "iterations": n_iter,
        "complete": complete, "trials_done": len(records),
        "trials_wanted": g.cond.until_completed or g.cond.trials, "dynamic": g.dynamic,
        "trials": [trial_row(r) for r in records],
        "failed_trials": [{"trial": r["trial"], "outcome": r["outcome"], "reason": r["failure"]["reason"]}
                          for r in records if "failure" in r],
        "final_velocity_cms": {"mean": mean, "std": std, "n": len(fin)},
        "period_s": period,
        "final_distance_cm_per_iteration": per_iteration({"mean": mean, "std": std, "n": len(fin)}, period),
        "upside_down_trials": sum((r.get("upside_down_s") or 0) > 0 for r in records),
        "series": series([r for r in records if r["outcome"] == "completed"], n_iter),
    }
    extra = getattr(ALL[g.sweep.analysis], "group_metrics", None)
    if extra:
        out.update(extra(records))
    return out


def results(sweep, objs, module_names) -> dict:
    """The sweep's results file: every group, the experiment's numbers, and
    how much of it is done.  Only trial records go in, so the same trials
    give the same file, however and wherever they ran."""
    groups = []
    for g in objs:
        r = group_result(g, g.cond.iterations)
        names = module_names(g.robot)
        r["modules"] = len(names)
        if sweep.analysis == "fig4":
            r["legs"] = sum(n.startswith(("xleg", "yleg")) for n in names)
        groups.append(r)
    return {"sweep": sweep.tag, "title": sweep.title, "quick": sweep.quick,
            "complete": all(g["complete"] for g in groups),
            "trials_done": sum(g["trials_done"] for g in groups),
            "groups": groups, "metrics": ALL[sweep.analysis].metrics(groups, objs, sweep)}
