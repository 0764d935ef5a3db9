"""From trial records to one sweep's results (results.json): velocity
series, and the numbers each of the paper's experiments states.

Definitions (also in results/REPORT.md):
- final velocity: a trial's mean velocity over its last 10 % of iterations.
- contributing legs (Fig. 4): at iteration k, the fraction c(k) of leg
  modules whose greedy action (unique largest Q) turns them the right way for
  their side, for the better of the two walking directions.
- convergence: the first k with c(k) >= 0.85; time k * T.
- divergence: after convergence, c(k) falls below 0.5 (half the legs lost:
  a major drop); one event per fall, counted again only after c(k) has come
  back to >= 0.85.
- distance per iteration: velocity (cm/s) x T, the cm the centre of mass
  moved in one iteration (the authors' logged reward, results/REPORT.md).
- falls (Fig. 6): "tilt", our test (the mean up axis past 60 deg, any time
  in the trial); "authors", the robot file's falls: test, the authors' own
  (its verdict, more than 25 counted samples). Older records without the
  fall watch count a trial ended as "fell" as a tilt fall, authors unknown.
- time to 90 % (CPG and links sweeps): the end of the first plotted window
  (window_of iterations) whose mean velocity reaches 90 % of the trial's
  final velocity; none if the final velocity is not positive.
"""
from __future__ import annotations

import math
import statistics
from pathlib import Path

import numpy as np

CONVERGED, DIVERGED = 0.85, 0.5
PAPER_FIT = (52.0, 182.0)             # s per module, s (paper V-B)
PAPER_FALL = {"mtran-mini-walker": 0.23, "mtran-caterpillar": 0.08, "mtran-walker": 0.47}
# The paper's "cm/sec" (V-C); most likely cm per 7-s iteration (REPORT.md, "Units")
PAPER_MILLIPEDE3 = {"learning": 13.3, "blind": 9.9}
FIT_MAX_MODULES = 60                  # the paper's fit interval: 4..24 legs


def _r(x, nd=6):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return None
    return round(float(x), nd)


def window_of(n_iter: int) -> int:
    """Iterations averaged per plotted point: at most ~100 points a curve."""
    return max(1, math.ceil(n_iter / 100))


def final_velocity(v: list[float]) -> float | None:
    if not v:  # a failed trial (crashed, timed out) has no velocity
        return None
    n = max(1, len(v) // 10)
    return float(np.mean(v[-n:])) * 100


def series(records: list[dict], n_iter: int) -> dict:
    """Mean and standard deviation over trials of window-mean velocities
    (cm/s), from the trials that ran all iterations."""
    w = window_of(n_iter)
    full = [r["velocity_mps"] for r in records if len(r["velocity_mps"]) == n_iter]
    if not full:
        return {"window": w, "t_min": [], "mean_cms": [], "std_cms": [], "n": 0}
    n_win = n_iter // w
    v = np.asarray(full)[:, :n_win * w].reshape(len(full), n_win, w).mean(axis=2) * 100
    period = records[0]["period_s"]
    return {"window": w, "n": len(full),
            "t_min": [_r((i + 1) * w * period / 60, 3) for i in range(n_win)],
            "mean_cms": [_r(x, 4) for x in v.mean(axis=0)],
            "std_cms": [_r(x, 4) for x in v.std(axis=0)]}


def converged_at(c: np.ndarray) -> int | None:
    hit = np.flatnonzero(c >= CONVERGED)
    return int(hit[0]) if len(hit) else None


def divergences(c: np.ndarray) -> int:
    n, armed = 0, False
    for x in c:
        if armed and x < DIVERGED:
            n, armed = n + 1, False
        elif x >= CONVERGED:
            armed = True
    return n


def _mean_std(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None
    return _r(np.mean(xs), 4), _r(np.std(xs), 4)


def _ms(xs) -> dict:
    mean, std = _mean_std(xs)
    return {"mean": mean, "std": std, "n": len(xs)}


def tilt_fell(r: dict) -> bool:
    if "tilt_fell_at_s" in r and r.get("stop_on_fall") is not None:
        return r["tilt_fell_at_s"] is not None
    return r["outcome"] == "fell"


def _trial_row(r: dict) -> dict:
    return {"trial": r["trial"], "seed": r["seed"], "outcome": r["outcome"],
            "iterations": r["iterations"],
            "final_velocity_cms": _r(final_velocity(r["velocity_mps"]), 4),
            "tilt_fell": tilt_fell(r), "authors_fell": r.get("authors_fell"),
            "authors_fall_count": r.get("authors_fall_count"),
            "upside_down_s": r.get("upside_down_s")}


def group_result(g, n_iter: int) -> dict:
    records, complete = g.selected()
    fin = [final_velocity(r["velocity_mps"]) for r in records if r["outcome"] == "completed"]
    mean, std = _mean_std(fin)
    period = records[0]["period_s"] if records else None
    out = {
        "condition": g.cond.label, "robot": Path(g.robot).stem, "iterations": n_iter,
        "complete": complete, "trials_done": len(records),
        "trials_wanted": g.cond.until_completed or g.cond.trials, "dynamic": g.dynamic,
        "trials": [_trial_row(r) for r in records],
        "failed_trials": [{"trial": r["trial"], "outcome": r["outcome"], "reason": r["failure"]["reason"]}
                          for r in records if "failure" in r],
        "final_velocity_cms": {"mean": mean, "std": std, "n": len(fin)},
        "period_s": period,
        "final_distance_cm_per_iteration": _per_iteration({"mean": mean, "std": std, "n": len(fin)}, period),
        "upside_down_trials": sum((r.get("upside_down_s") or 0) > 0 for r in records),
        "series": series([r for r in records if r["outcome"] == "completed"], n_iter),
    }
    if g.sweep.analysis == "fig4":
        out.update(_legs(records))
    return out


def _per_iteration(ms: dict, period: float | None) -> dict:
    """A cm/s mean and sd as cm per iteration of T s."""
    if ms.get("mean") is None or period is None:
        return {"mean": None, "std": None, "n": ms.get("n", 0)}
    return {"mean": _r(ms["mean"] * period, 4), "std": _r(ms["std"] * period, 4), "n": ms["n"]}


def _legs(records: list[dict]) -> dict:
    per = []
    for r in records:
        if "legs" not in r:  # a failed trial
            continue
        c = np.maximum(r["legs"]["forward"], r["legs"]["backward"])
        k = converged_at(c)
        hours = r["iterations"] * r["period_s"] / 3600
        per.append({"trial": r["trial"], "converged_iteration": k,
                    "converged_s": _r(k * r["period_s"], 1) if k is not None else None,
                    "divergences": divergences(c), "hours": _r(hours, 4),
                    "final_contributing": _r(c[-1], 4)})
    t_mean, t_std = _mean_std([p["converged_s"] for p in per])
    d_mean, d_std = _mean_std([p["divergences"] / p["hours"] for p in per if p["hours"]])
    return {"per_trial": per,
            "converged": sum(p["converged_iteration"] is not None for p in per),
            "convergence_s": {"mean": t_mean, "std": t_std},
            "divergences_per_hour": {"mean": d_mean, "std": d_std}}


def fit(points: list[tuple[int, float]]) -> dict | None:
    """Least squares time = a * modules + b over individual trials."""
    if len({m for m, _ in points}) < 2:
        return None
    x, y = np.array([p[0] for p in points], float), np.array([p[1] for p in points], float)
    a, b = np.polyfit(x, y, 1)
    resid = y - (a * x + b)
    r2 = 1 - resid.var() / y.var() if y.var() > 0 else 1.0
    return {"per_module_s": _r(a, 2), "offset_s": _r(b, 1), "r2": _r(r2, 3), "n": len(points),
            "modules": sorted({int(m) for m, _ in points})}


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
    fn = {"fig3": _fig3, "fig4": _fig4, "fig5": _fig5, "fig6": _fig6, "cpg": _cpg,
          "links": _links}[sweep.analysis]
    return {"sweep": sweep.tag, "title": sweep.title, "quick": sweep.quick,
            "complete": all(g["complete"] for g in groups),
            "trials_done": sum(g["trials_done"] for g in groups),
            "groups": groups, "metrics": fn(groups, objs, sweep)}


def _fig3(groups, objs, sweep) -> dict:
    cond = sweep.conditions[0]
    n = cond.iterations
    marks = [0] + [ev["iteration"] for ev in cond.experiment_doc.get("events", [])] + [n]
    names = ["crawler", "quadruped", "fault", "reactivated"]
    out = {"events": [{"iteration": ev["iteration"], "t_min": _r(ev["iteration"] * cond.experiment_doc["period"] / 60, 3),
                       "what": next(k for k in ("reconfigure", "sequence", "fault", "reactivate") if k in ev)}

                      for ev in cond.experiment_doc.get("events", [])], "phases": []}
    raw = {g.cond.label: [r["velocity_mps"] for r in g.selected()[0]] for g in objs}
    for i, name in enumerate(names[:len(marks) - 1]):
        a, b = marks[i], marks[i + 1]
        late, early = max(a, b - max(1, (b - a) // 5)), min(b, a + max(1, (b - a) // 10))
        row = {"phase": name, "iterations": [a, b]}
        for label, v in raw.items():
            row[label] = {"late_cms": _ms([np.mean(x[late:b]) * 100 for x in v if len(x) >= b]),
                          "early_cms": _ms([np.mean(x[a:early]) * 100 for x in v if len(x) >= b])}
        out["phases"].append(row)
    out["reconfiguration"] = _reconfiguration(objs, cond.experiment_doc.get("events", []))
    return out


def _reconfiguration(objs, events) -> dict:
    """The reconfiguration as motion (a `sequence` event): how the trials'
    sequences ended, how long they took, and the velocity in the iteration
    before, during (its reward is marked in the log) and after it."""
    k = next((ev["iteration"] for ev in events if "sequence" in ev), None)
    if k is None:
        return {}
    out = {"iteration": k}
    for g in objs:
        recs = g.selected()[0]
        rc = [x for r in recs for x in r.get("reconfigurations", []) if x["iteration"] == k]
        v = [r["velocity_mps"] for r in recs if len(r["velocity_mps"]) > k + 1]
        out[g.cond.label] = {
            "done": sum(x["outcome"] == "done" for x in rc), "trials": len(recs),
            "duration_s": _ms([x["duration_s"] for x in rc if x["outcome"] == "done"]),
            "before_cms": _ms([x[k - 1] * 100 for x in v]), "during_cms": _ms([x[k] * 100 for x in v]),
            "after_cms": _ms([x[k + 1] * 100 for x in v])}
    return out


def _fig4(groups, objs, sweep) -> dict:
    pts_paper, pts_all = [], []
    for g in groups:
        modules = g["modules"]
        for p in g["per_trial"]:
            if p["converged_s"] is not None:
                pts_all.append((modules, p["converged_s"]))
                if modules <= FIT_MAX_MODULES:
                    pts_paper.append((modules, p["converged_s"]))
    return {"fit_to_60_modules": fit(pts_paper), "fit_all": fit(pts_all),
            "paper_fit": {"per_module_s": PAPER_FIT[0], "offset_s": PAPER_FIT[1]},
            "definitions": {"converged_fraction": CONVERGED, "diverged_fraction": DIVERGED}}


def _fig5(groups, objs, sweep) -> dict:
    """Final velocities, and how many learning trials ended clearly above
    random movement (final velocity > random mean + 2 sd): the paper's "all
    the 40 experimental trials converged to good performing gaits"."""
    out, per_it, good = {}, {}, {}
    for g in groups:
        out.setdefault(g["robot"], {})[g["condition"]] = g["final_velocity_cms"]
        per_it.setdefault(g["robot"], {})[g["condition"]] = g["final_distance_cm_per_iteration"]
    for robot, c in out.items():
        rnd = c.get("random") or {}
        lrn = next((g for g in groups if g["robot"] == robot and g["condition"] == "learning"), None)
        if rnd.get("mean") is not None and lrn:
            bar = rnd["mean"] + 2 * rnd["std"]
            fins = [t["final_velocity_cms"] for t in lrn["trials"] if t["outcome"] == "completed"]
            good[robot] = {"above": sum(f > bar for f in fins), "of": len(fins), "threshold_cms": _r(bar, 4)}
    return {"final_velocity_cms": out, "final_distance_cm_per_iteration": per_it,
            "paper_millipede3_cms": PAPER_MILLIPEDE3, "learning_above_random": good}


def _rate(n: int, of: int):
    return _r(n / of, 4) if of else None


def _fig6(groups, objs, sweep) -> dict:
    """Per robot and condition: trials ended by a fall (fall_rate, of all
    trials run), and each fall test's rate over those trials."""
    out = {}
    for g in groups:
        trials = g["trials"]
        outcomes = [t["outcome"] for t in trials]
        n_tilt = sum(t["tilt_fell"] for t in trials)
        known = [t for t in trials if t["authors_fell"] is not None]
        n_auth = sum(t["authors_fell"] for t in known)
        row = {"trials_run": len(outcomes), "completed": outcomes.count("completed"),
               "fell": outcomes.count("fell"), "physics_failure": outcomes.count("physics_failure"),
               "fall_rate": _rate(outcomes.count("fell"), len(outcomes)),
               "tilt_fell": n_tilt, "fall_rate_tilt": _rate(n_tilt, len(trials)),
               "authors_fell": n_auth if known else None, "authors_known": len(known),
               "fall_rate_authors": _rate(n_auth, len(known)),
               "final_velocity_cms": g["final_velocity_cms"],
               "final_distance_cm_per_iteration": g["final_distance_cm_per_iteration"]}
        if g["condition"] == "learning":
            row["paper_fall_rate"] = PAPER_FALL.get(g["robot"])
        out.setdefault(g["robot"], {})[g["condition"]] = row
    return {"robots": out}


# ---- issue 18: the CPG family, and learning when the links fail ----------

# Where the paper's strategy ran each robot: (sweep, condition).
PAPER_RUNS = {"atron-crawler": ("fig3", "learning")}
PAPER_RUNS.update({r: ("fig5", "learning") for r in
                   ("atron-snake7", "atron-millipede2", "atron-millipede3", "atron-quadrupedal-gt")})
PAPER_RUNS.update({r: ("fig6", "learning") for r in ("mtran-caterpillar", "mtran-mini-walker", "mtran-walker")})


def time_to_90(v: list[float], period: float, n_iter: int) -> float | None:
    fin = final_velocity(v)
    if fin <= 0:
        return None
    w = window_of(n_iter)
    for i in range(len(v) // w):
        if np.mean(v[i * w:(i + 1) * w]) * 100 >= 0.9 * fin:
            return (i + 1) * w * period
    return None


def _family_stats(records: list[dict], n_iter: int) -> dict:
    """Final velocity and time to 90 % over completed trials; falls over all,
    with the robot time at which they ended the trial (to the iteration)."""
    done = [r for r in records if r["outcome"] == "completed"]
    fell_s = sorted(len(r["velocity_mps"]) * r["period_s"] for r in records if r["outcome"] == "fell")
    return {"trials": len(records), "completed": len(done), "fell": len(fell_s),
            "fall_median_s": statistics.median(fell_s) if fell_s else None,
            "final_velocity_cms": _ms([final_velocity(r["velocity_mps"]) for r in done]),
            "t90_s": _ms([t for t in (time_to_90(r["velocity_mps"], r["period_s"], n_iter) for r in done)
                          if t is not None]),
            "series": series(done, n_iter)}


def paper_records(robot: str, n_iter: int) -> tuple[list[dict], str | None]:
    """The paper's strategy on `robot` from its figure's trials on disk, cut
    to the first n_iter iterations: a trial that ran them counts as
    completed, one that ended earlier keeps its outcome."""
    from . import runner
    from . import spec as sp
    name, label = PAPER_RUNS.get(robot, (None, None))
    root = sp.results_root()
    if name is None or not (root / name / "results.json").is_file():
        return [], None
    groups = [g for g in runner.groups_of(sp.load(name, quick=False), root, keep_logs=True)
              if g.cond.label == label and Path(g.robot).stem == robot]
    out = []
    for g in groups:
        for r in g.selected()[0]:
            v = r["velocity_mps"]
            ran = len(v) >= n_iter
            out.append({"velocity_mps": v[:n_iter], "period_s": r["period_s"], "trial": r["trial"],
                        "outcome": "completed" if ran else r["outcome"]})
    return out, name


def _verdict(a: dict, b: dict, higher_better: bool = True) -> str:
    """a against b: better or worse when the means differ by more than twice
    the standard error of the difference, otherwise no clear difference."""
    if not a["n"] or not b["n"]:
        return "no completed trial"
    if a.get("mean") is None or b.get("mean") is None or a["n"] < 2 or b["n"] < 2:
        return "not enough trials"
    se = math.sqrt(a["std"] ** 2 / a["n"] + b["std"] ** 2 / b["n"])
    d = a["mean"] - b["mean"]
    if abs(d) <= 2 * se:
        return "no clear difference"
    return "better" if (d > 0) == higher_better else "worse"


def _fall_rate(stats: dict) -> dict:
    """The share of trials that fell as the mean of a 0/1 outcome, for _verdict."""
    p = stats["fell"] / stats["trials"] if stats["trials"] else None
    return {"mean": p, "std": math.sqrt(p * (1 - p)) if p is not None else None, "n": stats["trials"]}


def _cpg(groups, objs, sweep) -> dict:
    robots: dict = {}
    for g in objs:
        recs, _ = g.selected()
        fam = g.cond.label.split("-")[0]
        robots.setdefault(Path(g.robot).stem, {"iterations": g.cond.iterations})[fam] = \
            _family_stats(recs, g.cond.iterations)
    for robot, row in robots.items():
        recs, source = paper_records(robot, row["iterations"])
        row["paper"] = _family_stats(recs, row["iterations"]) if recs else None
        row["paper_source"] = source
        if row["paper"]:
            for fam in ("hill", "spsa"):
                if fam in row:
                    row[f"{fam}_vs_paper"] = {
                        "final_velocity": _verdict(row[fam]["final_velocity_cms"], row["paper"]["final_velocity_cms"]),
                        "t90": _verdict(row[fam]["t90_s"], row["paper"]["t90_s"], higher_better=False),
                        "falls": _verdict(_fall_rate(row[fam]), _fall_rate(row["paper"]), higher_better=False)}
    return {"robots": robots}


def _links(groups, objs, sweep) -> dict:
    """Per family and robot, one row per link setting."""
    out: dict = {}
    for g in objs:
        fam, robot, m, r = g.cond.label.split("-")
        links = g.cond.experiment_doc.get("links", {})
        stats = _family_stats(g.selected()[0], g.cond.iterations)
        stats.pop("series")
        stats.update({"message_loss": links.get("loss", 0), "reward_loss": links.get("reward_loss", 0)})
        out.setdefault(robot, {}).setdefault(fam, []).append(stats)
    for robot in out.values():
        for rows in robot.values():
            rows.sort(key=lambda x: (x["reward_loss"], x["message_loss"]))
            base = next((x for x in rows if x["message_loss"] == 0 and x["reward_loss"] == 0), None)
            for x in rows:
                if base and x is not base:
                    x["vs_no_loss"] = _verdict(x["final_velocity_cms"], base["final_velocity_cms"])
    return {"robots": out}
