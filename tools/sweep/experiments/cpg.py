"""Beyond the paper (issues 18, 29): CPG learners (hill climbing, SPSA)
against the paper's strategy on the robots of Figs. 3, 5 and 6.

A CPG trial is measured as the paper's strategy is, by its greedy gait:
every iteration k with k % eval_every == 0 plays the incumbent (the FMUs'
`eval_every`, read from the condition's controller settings), and its
reward is the incumbent's velocity; the other iterations explore, and
their velocity is kept beside it.  The paper's strategy plays its greedy
action 96 % of the time: all its iterations count (eval_every 1).

Per trial (completed trials):
- final velocity: the mean incumbent velocity over the last 10 % of
  iterations, at least eval_every of them (exploring velocity: the other
  iterations there);
- time to 90 %: the end of the first plotted window (records.window_of)
  whose mean incumbent velocity reaches 90 % of the final one;
- climb factor: final velocity over the mean incumbent velocity of the
  first ten iterations (the start gait for a CPG: iterations 0 and 5);
- upside-down time: sim_host's watch (s), over all trials.
Means come with 95 % Student t intervals, fall shares with Wilson's.
"""
from __future__ import annotations

import json
import statistics
import warnings
from pathlib import Path

import numpy as np

from ..plots import plt, title
from ..records import rnd, window_of
from ..stats import VERSUS_RULE, mean_ci, versus, versus_falls, wilson
from ..text import falls

# Where the paper's strategy ran each robot: (sweep, condition).
PAPER_RUNS = {"atron-crawler": ("fig3", "learning")}
PAPER_RUNS.update({r: ("fig5", "learning") for r in
                   ("atron-snake7", "atron-millipede2", "atron-millipede3", "atron-quadrupedal-gt")})
PAPER_RUNS.update({r: ("fig6", "learning") for r in ("mtran-caterpillar", "mtran-mini-walker", "mtran-walker")})

FAMILY = {"paper": ("k", "paper's strategy"), "hill": ("tab:green", "CPG, hill climbing"),
          "spsa": ("tab:purple", "CPG, SPSA"), "cpg": ("tab:green", "CPG, hill climbing")}


def paper_records(robot: str, n_iter: int) -> tuple[list[dict], str | None]:
    """The paper's strategy on `robot` from its figure's trials on disk, cut
    to the first n_iter iterations: a trial that ran them counts as
    completed, one that ended earlier keeps its outcome."""
    from .. import runner
    from .. import spec as sp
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
            whole = len(v) <= n_iter  # the trial's own fall watch covers just these iterations
            out.append({"velocity_mps": v[:n_iter], "period_s": r["period_s"], "trial": r["trial"],
                        "outcome": "completed" if ran else r["outcome"],
                        "upside_down_s": r.get("upside_down_s") if whole else None,
                        "authors_fell": r.get("authors_fell") if whole else None})
    return out, name


START_ITERATIONS = 10  # the climb factor's denominator: the first ten iterations


def eval_every(cond) -> int:
    """The condition's greedy-evaluation interval (its controller's
    eval_every); refused if the experiment does not say it."""
    every = (cond.experiment_doc.get("controller") or {}).get("eval_every")
    if not isinstance(every, int) or every < 1:
        raise ValueError(f"{cond.experiment}: condition {cond.label}: controller.eval_every is missing "
                         "(fix: set eval_every under controller, as tools/experiments/cpg-fig5.yaml does)")
    return every


def _mean(v, ks) -> float | None:
    return float(np.mean([v[k] for k in ks])) * 100 if len(ks) else None


def trial_numbers(v: list[float], period: float, n_iter: int, every: int) -> dict:
    """One trial's incumbent and exploring velocity (cm/s), time to 90 % and
    climb factor (module docstring)."""
    n = len(v)
    last = range(max(0, n - max(1, n // 10, every)), n)  # at least one evaluation (short QUICK trials)
    final = _mean(v, [k for k in last if k % every == 0])
    explore = _mean(v, [k for k in last if k % every]) if every > 1 else None
    start = _mean(v, [k for k in range(min(n, START_ITERATIONS)) if k % every == 0])
    t90 = None
    if final is not None and final > 0:
        w = window_of(n_iter)
        for i in range(n // w):
            g = _mean(v, [k for k in range(i * w, (i + 1) * w) if k % every == 0])
            if g is not None and g >= 0.9 * final:
                t90 = (i + 1) * w * period
                break
    climb = final / start if final is not None and start is not None and start > 0 else None
    return {"final_cms": final, "explore_cms": explore, "start_cms": start, "t90_s": t90, "climb": climb}


def _ci(xs) -> dict:
    """mean_ci with "std" (for versus) and the values rounded."""
    r = mean_ci([x for x in xs if x is not None])
    out = {k: rnd(r[k], 4) for k in ("mean", "lo", "hi")}
    return {**out, "std": rnd(r["sd"], 4) if r["sd"] is not None else 0.0, "n": r["n"]}


def _series(done: list[dict], n_iter: int, every: int, greedy: bool) -> dict:
    """Mean and sd over full trials of each window's incumbent (greedy) or
    exploring velocity (cm/s)."""
    w = window_of(n_iter)
    full = [r["velocity_mps"] for r in done if len(r["velocity_mps"]) == n_iter]
    n_win = n_iter // w
    if not full or (not greedy and every == 1):
        return {"window": w, "t_min": [], "mean_cms": [], "std_cms": [], "n": 0}
    period = done[0]["period_s"]
    rows = []
    for v in full:
        row, prev = [], None
        for i in range(n_win):
            ks = [k for k in range(i * w, (i + 1) * w) if (k % every == 0) == greedy]
            prev = _mean(v, ks) if ks else prev  # a window without an evaluation keeps the last one
            row.append(prev)
        rows.append(row)
    a = np.array([[np.nan if x is None else x for x in row] for row in rows])
    with warnings.catch_warnings():  # a window before the first exploring iteration has none
        warnings.simplefilter("ignore", RuntimeWarning)
        mean, sd = np.nanmean(a, axis=0), np.nanstd(a, axis=0)
    return {"window": w, "n": len(full), "t_min": [rnd((i + 1) * w * period / 60, 3) for i in range(n_win)],
            "mean_cms": [rnd(x, 4) for x in mean], "std_cms": [rnd(x, 4) for x in sd]}


def family_stats(records: list[dict], n_iter: int, every: int) -> dict:
    """A family's numbers on one robot: velocity, time and climb over
    completed trials, falls and upside-down time over all trials."""
    done = [r for r in records if r["outcome"] == "completed"]
    per = [trial_numbers(r["velocity_mps"], r["period_s"], n_iter, every) for r in done]
    fell_s = sorted(len(r["velocity_mps"]) * r["period_s"] for r in records if r["outcome"] == "fell")
    known = [r for r in records if r.get("authors_fell") is not None]
    n_auth = sum(bool(r["authors_fell"]) for r in known)
    up = [r.get("upside_down_s") for r in records if r.get("upside_down_s") is not None]
    return {"trials": len(records), "completed": len(done), "fell": len(fell_s), "eval_every": every,
            "fall_median_s": statistics.median(fell_s) if fell_s else None,
            "fell_share": wilson(len(fell_s), len(records)),
            "authors_fell": n_auth if known else None, "authors_known": len(known),
            "authors_fell_share": wilson(n_auth, len(known)) if known else None,
            "upside_down_s": {"median": rnd(statistics.median(up), 1) if up else None,
                              "mean": _ci(up), "trials": sum(x > 0 for x in up), "of": len(up)},
            "final_velocity_cms": _ci([p["final_cms"] for p in per]),
            "exploring_velocity_cms": _ci([p["explore_cms"] for p in per]) if every > 1 else None,
            "start_velocity_cms": _ci([p["start_cms"] for p in per]),
            "t90_s": _ci([p["t90_s"] for p in per]),
            "climb_factor": _ci([p["climb"] for p in per]),
            "climbed_2x": sum(p["climb"] is not None and p["climb"] >= 2 for p in per),
            "per_trial": [{"trial": r["trial"], **{k: rnd(x, 4) for k, x in p.items()}}
                          for r, p in zip(done, per)],
            "series": _series(done, n_iter, every, greedy=True),
            "exploring_series": _series(done, n_iter, every, greedy=False)}


def metrics(groups, objs, sweep) -> dict:
    robots: dict = {}
    for g in objs:
        recs, _ = g.selected()
        fam = g.cond.label.split("-")[0]
        robots.setdefault(Path(g.robot).stem, {"iterations": g.cond.iterations})[fam] = \
            family_stats(recs, g.cond.iterations, eval_every(g.cond))
    for robot, row in robots.items():
        recs, source = paper_records(robot, row["iterations"])
        row["paper"] = family_stats(recs, row["iterations"], 1) if recs else None
        row["paper_source"] = source
        if row["paper"]:
            for fam in ("hill", "spsa"):
                if fam in row:
                    row[f"{fam}_vs_paper"] = {
                        "final_velocity": versus(row[fam]["final_velocity_cms"], row["paper"]["final_velocity_cms"]),
                        "t90": versus(row[fam]["t90_s"], row["paper"]["t90_s"], higher_better=False),
                        "climb": versus(row[fam]["climb_factor"], row["paper"]["climb_factor"]),
                        "falls": versus_falls(row[fam], row["paper"])}
    return {"robots": robots}


def ci_text(d: dict | None, nd=2) -> str:
    """A mean with its 95 % interval: "1.23 [1.05, 1.41]"."""
    if not d or d.get("mean") is None:
        return "-"
    if d.get("lo") is None:
        return f"{d['mean']:.{nd}f} (n=1)"
    return f"{d['mean']:.{nd}f} [{d['lo']:.{nd}f}, {d['hi']:.{nd}f}]"


def share_text(w: dict | None) -> str:
    if not w or not w["n"]:
        return "-"
    return f"{w['k']}/{w['n']} [{100 * w['lo']:.0f}-{100 * w['hi']:.0f} %]"


NAMES = {"paper": "paper", "hill": "CPG hill", "spsa": "CPG SPSA"}


def tuning_table(robots) -> list[str]:
    """results/cpg-tune/TUNING.md (make cpg-tune), if it was run, and the
    robots of this sweep it never used."""
    from .. import spec as sp
    path = sp.results_root() / "cpg-tune" / "TUNING.md"
    if not path.is_file():
        return ["Tuning: not run (`make cpg-tune`)."]
    tuned = json.loads((path.parent / "tuning.json").read_text())["grid"]["robots"]
    unseen = [r for r in robots if r not in {Path(t).stem for t in tuned}]
    return path.read_text().rstrip("\n").split("\n") + [
        "", "The settings chosen there are frozen in tools/experiments/cpg-*.yaml (hill climbing) and "
        "tools/experiments/sweeps/cpg.yaml (SPSA). Robots never used for tuning: " + ", ".join(unseen) + "."]


def table(res):
    rows = ["| robot | strategy | trials (completed) | final velocity, incumbent (cm/s) | exploring (cm/s) | "
            "time to 90 % (s) | climb factor (>= 2x) | fell by the authors' test | ended by a fall | "
            "upside down: trials, median s | vs paper (velocity; time; climb; falls) |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for robot, r in res["metrics"]["robots"].items():
        for fam in ("paper", "hill", "spsa"):
            st = r.get(fam)
            if not st:
                if fam == "paper":
                    rows.append(f"| {robot} | paper | no paper results on disk | | | | | | | | |")
                continue
            v = r.get(f"{fam}_vs_paper")
            vs = f"{v['final_velocity']}; {v['t90']}; {v['climb']}; {v['falls']}" if v else ""
            src = f" (from {r['paper_source']}, first {r['iterations']} iterations)" if fam == "paper" else ""
            up = st["upside_down_s"]
            rows.append(f"| {robot} | {NAMES[fam]}{src} | {st['trials']} ({st['completed']}) | "
                        f"{ci_text(st['final_velocity_cms'])} | {ci_text(st['exploring_velocity_cms'])} | "
                        f"{ci_text(st['t90_s'], 0)} | {ci_text(st['climb_factor'], 1)} "
                        f"({st['climbed_2x']}/{st['completed']}) | {share_text(st['authors_fell_share'])} | "
                        f"{falls(st)} | {up['trials']}/{up['of']}, "
                        f"{'-' if up['median'] is None else up['median']:} | {vs} |")
    every = sorted({st["eval_every"] for r in res["metrics"]["robots"].values()
                    for fam, st in r.items() if fam in ("hill", "spsa") and isinstance(st, dict)})
    rows += ["", "Incumbent velocity: a CPG trial's reward in its greedy evaluation iterations "
             f"(k % eval_every == 0, eval_every {', '.join(map(str, every))}: one iteration of T in "
             f"{', '.join(map(str, every))}), over the last 10 % of iterations; exploring: the other "
             "iterations there. The paper's strategy counts every iteration (it plays its greedy action "
             "96 % of the time), cut to the CPG trials' iterations. Climb factor: that final velocity over "
             "the first ten iterations' incumbent velocity. Intervals: 95 %, Student t over completed "
             "trials; fall shares Wilson. Fell by the authors' test: the robot file's falls test over the "
             "whole trial (ATRON robots have none: '-'); ended by a fall: trials the fall test stopped "
             "(Fig. 6 settings). Upside down: sim_host's watch (more than 120 deg for 3 s). Versus the "
             f"paper: {VERSUS_RULE} (shorter time and fewer falls are better).", ""]
    return rows + tuning_table(list(res["metrics"]["robots"]))


def cpg(res: dict):
    """Velocity against time per robot: the paper's strategy and both CPG learners."""
    robots = res["metrics"]["robots"]
    fig, axes = plt.subplots(len(robots), 1, figsize=(8, 2.6 * len(robots)), squeeze=False)
    for ax, (robot, row) in zip(axes[:, 0], robots.items()):
        fallen = []
        for fam in ("paper", "hill", "spsa"):
            st = row.get(fam)
            if not st or not st["series"]["n"]:
                if st and st["fell"]:
                    fallen.append(f"{FAMILY[fam][1]}: no trial completed, {st['fell']}/{st['trials']} fell "
                                  f"(median at {st['fall_median_s'] / 60:.1f} min)")
                continue
            s, (color, name) = st["series"], FAMILY[fam]
            ax.errorbar(s["t_min"], s["mean_cms"], yerr=s["std_cms"], color=color, lw=1, elinewidth=0.5,
                        capsize=0, label=f"{name}{', incumbent' if fam != 'paper' else ''} (n={s['n']})")
            x = st.get("exploring_series") or {}
            if x.get("n"):
                ax.plot(x["t_min"], x["mean_cms"], color=color, lw=0.8, ls="--", label=f"{name}, exploring")
        if fallen:  # no completed trial to draw: say why the curve is missing
            ax.text(0.02, 0.95, "\n".join(fallen), transform=ax.transAxes, va="top", fontsize=7)
        ax.set(ylabel="velocity (cm/s)", title=robot)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("time (min)")
    fig.suptitle(title(res, "CPG learners against the paper's strategy"), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    return fig


def cpg_falls(res: dict):
    """Per robot and family: the share of trials that fell (the authors'
    test where the robot has one, else the trials a fall ended) with its
    Wilson interval, and the upside-down time of each trial."""
    robots = res["metrics"]["robots"]
    fams = ("paper", "hill", "spsa")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6))
    width = 0.27
    for j, fam in enumerate(fams):
        color, name = FAMILY[fam]
        for i, (robot, row) in enumerate(robots.items()):
            st = row.get(fam)
            if not st or not st["trials"]:
                continue
            w = st["authors_fell_share"] or st["fell_share"]
            x = i + (j - 1) * width
            a1.bar(x, 100 * w["rate"], width, color=color, label=name if i == 0 else None,
                   yerr=[[100 * (w["rate"] - w["lo"])], [100 * (w["hi"] - w["rate"])]], capsize=2)
            if st["upside_down_s"]["mean"]["mean"] is not None:
                m = st["upside_down_s"]["mean"]
                a2.bar(x, m["mean"], width, color=color, label=name if i == 0 else None,
                       yerr=None if m["lo"] is None else [[m["mean"] - m["lo"]], [m["hi"] - m["mean"]]], capsize=2)
    for ax in (a1, a2):
        ax.set_xticks(range(len(robots)))
        ax.set_xticklabels(list(robots), fontsize=7, rotation=15)
        ax.legend(fontsize=7)
    a1.set(ylabel="trials fallen (%)", title="falls: the authors' test (M-TRAN) or a fall ending the trial")
    a2.set(ylabel="upside down (s per trial)", title="time upside down (mean, 95 % interval)")
    fig.suptitle(title(res, "CPG learners and the paper's strategy: falls and flips"), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


MAKE_TARGET = "fig-cpg"  # beyond the paper: its own section in the report (experiments/__init__.py)
FIGURES = {"cpg": cpg, "cpg-falls": cpg_falls}
