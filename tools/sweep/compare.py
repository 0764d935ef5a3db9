"""The paper's numbers next to the previous results and the new ones.

`numbers(root)` reads each sweep's results.json into one row per number the
paper states (display strings with their units); `snapshot(root)` keeps
them as results/previous.json, so that after a rerun the report can show
what the numbers were (`python -m sweep snapshot`, PYTHONPATH=tools)."""
from __future__ import annotations

import json
import re
from pathlib import Path

from .analysis import PAPER_FALL, PAPER_MILLIPEDE3
from .report import NAMES, _fmt, _ms, _pct, fig3_claims

PREVIOUS = "previous.json"


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:60]


def _fig3(res):
    for text, paper, got, a, b in fig3_claims(res):
        yield f"fig3.{_slug(text)}", f"Fig. 3: {text}", paper, \
            f"{got} ({_fmt(a.get('mean'), 2)} vs {_fmt(b.get('mean'), 2)} cm/s)"


def _fig4(res):
    f = res["metrics"]["fit_to_60_modules"] or {}
    yield "fig4.per-module", "Fig. 4: convergence time per module (fit to 60 modules)", "52 s", \
        f"{_fmt(f.get('per_module_s'), 1)} s"
    yield "fig4.offset", "Fig. 4: convergence time offset", "182 s", f"{_fmt(f.get('offset_s'), 0)} s"


def _fig5(res):
    m = res["metrics"]
    fv, per_it = m["final_velocity_cms"].get("atron-millipede3", {}), \
        m.get("final_distance_cm_per_iteration", {}).get("atron-millipede3", {})
    for cond, paper in PAPER_MILLIPEDE3.items():
        v = (fv.get(cond) or {}).get("mean")
        d = (per_it.get(cond) or {}).get("mean")
        period = 7.0  # the fig5 experiments' T
        d = d if d is not None else (v * period if v is not None else None)
        name = "learning" if cond == "learning" else "blind random search (ours; the authors' code has none)"
        yield f"fig5.millipede3.{cond}", f"Fig. 5: millipede-3, {name} (paper \"{paper} cm/sec\")", \
            f"{paper}", f"{_fmt(v, 2)} cm/s = {_fmt(d, 1)} cm per iteration"
    good = m.get("learning_above_random", {})
    yield "fig5.above-random", "Fig. 5: learning trials ending above random movement", "40 of 40", \
        f"{sum(v['above'] for v in good.values())} of {sum(v['of'] for v in good.values())}"


def _fig6(res):
    for robot, c in res["metrics"]["robots"].items():
        lr = c.get("learning", {})
        paper = _pct(PAPER_FALL.get(robot))
        got = f"{_pct(lr.get('fall_rate'))} ended by a fall ({lr.get('fell', 0)} / {lr.get('trials_run', 0)})"
        if lr.get("fall_rate_tilt") is not None:
            got += f"; tilt test {_pct(lr['fall_rate_tilt'])}"
        if lr.get("authors_known"):
            got += f"; authors' test {_pct(lr.get('fall_rate_authors'))}"
        yield f"fig6.{robot}.falls", f"Fig. 6: {robot} falls over while learning", paper, got
        v = lr.get("final_velocity_cms") or {}
        d = lr.get("final_distance_cm_per_iteration") or {}
        if d.get("mean") is None and v.get("mean") is not None:
            d = {"mean": v["mean"] * 1.5, "std": v["std"] * 1.5}
        yield f"fig6.{robot}.velocity", f"Fig. 6: {robot} learning, final velocity", "curve only", \
            f"{_ms(v, 2)} cm/s = {_ms(d, 1)} cm per 1.5-s iteration"


ROWS = {"fig3": _fig3, "fig4": _fig4, "fig5": _fig5, "fig6": _fig6}


def numbers(root: Path, quick: bool = False) -> dict:
    out = {}
    for name in NAMES:
        path = root / (f"{name}-quick" if quick else name) / "results.json"
        if path.is_file():
            res = json.loads(path.read_text())
            for key, quantity, paper, value in ROWS[name](res):
                out[key] = {"quantity": quantity, "paper": paper, "value": value}
    return out


def snapshot(root: Path, source: str) -> Path:
    """results/previous.json: today's numbers, kept for the next report."""
    path = root / PREVIOUS
    path.write_text(json.dumps({"source": source, "numbers": numbers(root)}, indent=1, sort_keys=True) + "\n")
    return path


def table(root: Path, quick: bool = False) -> list[str]:
    prev_path = root / PREVIOUS
    if quick or not prev_path.is_file():
        return []
    prev = json.loads(prev_path.read_text())
    new = numbers(root)
    rows = ["## The paper's numbers: previous and new results", "",
            f"Previous: {prev['source']} (`{PREVIOUS}`); new: the results above.", "",
            "| quantity | paper | previous | new |", "|---|---|---|---|"]
    for key in list(prev["numbers"]) + [k for k in new if k not in prev["numbers"]]:
        p, n = prev["numbers"].get(key), new.get(key)
        row = n or p
        rows.append(f"| {row['quantity']} | {row['paper']} | {p['value'] if p else '-'} | {n['value'] if n else '-'} |")
    return rows + [""]


UNITS = """\
## Units: what the paper's "cm/sec" most likely is

Hypothesis (the authors' plotting scripts are not public, so this is an
inference): the paper's ATRON velocities, and the curves of its Fig. 6
(M-TRAN, T = 1.5 s), are the authors' logged reward, the distance in cm the
robot's centre moved in one learning iteration, not divided by T. The
authors' code (`JonKjaersgaard/alt-ussr` at 84fea846,
`home/davidc/onlineLearning/`):

- `locomoton/MotionRewardSystem.java:33-45`: each skill's reward is
  `cm.distance(oldCM)`, the centroid's displacement over the period, with no
  division by its duration.
- `SkillLearner.java:132-133`: `updateSkills(currentSkill, myRole,
  controller.getTime() - startTime)` hands the raw reward and the period to
  the learner; `logReward(reward, ...)` logs the raw reward.
- `skills/SkillQ.java:190-191`: only the learner's update divides, `r =
  reward / evalTime`: the Q estimates are in m/s, the log is not.
- `SkillLearner.java:179-183`: module 0 writes the time and the raw reward
  to `rewards.txt`, the file a convergence graph would be drawn from.

The M-TRAN learner goes through the same `SkillLearner`, so its log is in
distance per 1.5-s iteration. Every table here gives cm/s and cm per
iteration (cm/s x T); the paper's numbers are compared in cm per iteration.
"""


def units(root: Path, quick: bool = False) -> list[str]:
    """The hypothesis, with today's millipede-3 numbers in both units."""
    rows = [UNITS]
    new = numbers(root, quick)
    for cond in PAPER_MILLIPEDE3:
        n = new.get(f"fig5.millipede3.{cond}")
        if n:
            rows.append(f"- {n['quantity']}: measured {n['value']}.")
    return rows + [""]


def blind_note() -> str:
    """Searched in the authors' code: no blind random search."""
    return ("The authors' code at 84fea846 has no blind random search: its `RANDOM` strategies "
            "(`skills/SkillRandom.java`, `SkillQ` `RANDOM`) draw a new random action every "
            "iteration, i.e. random movement; `SkillPSO` is a particle swarm, `SkillSystematic` a "
            "scripted test. Our blind random search (best whole table replayed, a fresh random "
            "table with probability 0.2) is therefore ours, labelled so.")
