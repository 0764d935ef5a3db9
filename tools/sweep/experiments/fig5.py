"""Fig. 5 (paper V-C): gait tables on joint-limited ATRON robots (snake,
millipedes, quadruped); learning against random movement and blind random
search; and the paper's unit, "cm/sec" (UNITS)."""
from __future__ import annotations

import json
from pathlib import Path

from .. import gait, plots, stats
from ..records import rnd, time_to_90
from ..text import diff, fmt, ms as ms_text

# The paper's "cm/sec" (V-C); most likely cm per 7-s iteration (UNITS)
PAPER_MILLIPEDE3 = {"learning": 13.3, "blind": 9.9}
PAPER_ALL_GOOD = 40                   # "all the 40 experimental trials converged to good performing gaits"
PERIOD_S = 7.0                        # the fig5 experiments' T
# "Compared to blind random search optimization the convergence speed is
# similar": similar = times to 90 % of the final velocity within this share
# of the learning trials' mean time (our choice; the paper gives none).
SIMILAR_SPEED = 0.25
# "the basic learning strategy fails to converge" on the snake: fails = its
# gain over random movement is below this share of the gait table's gain
# on the snake (our choice; the paper gives no number).
FAILS_SHARE = 0.5
BASIC_ROBOT, TABLE_SNAKE = "atron-snake7-basic", "atron-snake7"


def metrics(groups, objs, sweep) -> dict:
    """Final velocities, and how many learning trials ended clearly above
    random movement (final velocity > random mean + 2 sd): the paper's "all
    the 40 experimental trials converged to good performing gaits"."""
    out, per_it, good = {}, {}, {}
    for g in groups:
        out.setdefault(g["robot"], {})[g["condition"]] = g["final_velocity_cms"]
        per_it.setdefault(g["robot"], {})[g["condition"]] = g["final_distance_cm_per_iteration"]
    for robot, c in out.items():
        rn = c.get("random") or {}
        lrn = next((g for g in groups if g["robot"] == robot and g["condition"] == "learning"), None)
        if rn.get("mean") is not None and lrn:
            bar = rn["mean"] + 2 * rn["std"]
            fins = [t["final_velocity_cms"] for t in lrn["trials"] if t["outcome"] == "completed"]
            good[robot] = {"above": sum(f > bar for f in fins), "of": len(fins), "threshold_cms": rnd(bar, 4)}
    t90 = {}
    for g in objs:
        if g.cond.label in ("learning", "blind"):
            t90.setdefault(Path(g.robot).stem, {})[g.cond.label] = [
                time_to_90(r["velocity_mps"], r["period_s"], g.cond.iterations)
                for r in g.selected()[0] if r["outcome"] == "completed"]
    return {"final_velocity_cms": out, "final_distance_cm_per_iteration": per_it,
            "paper_millipede3_cms": PAPER_MILLIPEDE3, "learning_above_random": good,
            "t90_s": t90}


def _finals(res, robot, cond) -> list[float]:
    g = next((g for g in res["groups"] if g["robot"] == robot and g["condition"] == cond), None)
    return [t["final_velocity_cms"] for t in g["trials"] if t["outcome"] == "completed"] if g else []


def comparisons(res) -> list[dict]:
    """The paper's Fig. 5 numbers and claims against ours (stats.verdict)."""
    m, out = res["metrics"], []
    for cond, paper in PAPER_MILLIPEDE3.items():
        v = _finals(res, "atron-millipede3", cond)
        if len(v) < 2:
            continue
        name = "learning" if cond == "learning" else "blind random search (ours)"
        d = stats.mean_ci([x * PERIOD_S for x in v])
        out.append(stats.comparison(f"Fig. 5: millipede-3, {name}, cm per 7-s iteration (the paper's \"cm/sec\" "
                                    "as the authors' logged reward)", paper, d["mean"], d["lo"], d["hi"],
                                    unit="cm", n=d["n"], how="t interval of the trials' final velocities x T"))
        c = stats.mean_ci(v)
        out.append(stats.comparison(f"Fig. 5: millipede-3, {name}, cm/s (the paper's unit taken literally)", paper,
                                    c["mean"], c["lo"], c["hi"], unit="cm/s", n=c["n"],
                                    how="t interval of the trials' final velocities"))
    for robot in m["final_velocity_cms"]:
        lrn = _finals(res, robot, "learning")
        for other, claim in (("random", "learning beats random movement (final velocity, learning minus random)"),
                             ("blind", "learning finds better gaits than blind random search (ours) "
                                       "(learning minus blind)")):
            base = _finals(res, robot, other)
            if lrn and base:
                d = stats.diff_ci(base, lrn)
                out.append(stats.comparison(f"Fig. 5: {robot}, {claim}", 0, d["mean"], d["lo"], d["hi"], claim="rise",
                                            paper_text="yes, significantly", unit="cm/s", n=d["n"],
                                            how="Welch t interval of the difference"))
        t = (m.get("t90_s") or {}).get(robot, {})
        if t.get("learning") and t.get("blind"):
            d = stats.diff_ci(t["learning"], t["blind"])
            effect = SIMILAR_SPEED * float(sum(t["learning"]) / len(t["learning"]))
            out.append(stats.comparison(f"Fig. 5: {robot}, blind random search converges about as fast as learning "
                                        "(time to 90 % of the final velocity, blind minus learning)", 0, d["mean"],
                                        d["lo"], d["hi"], claim="none", effect=effect, paper_text="similar", unit="s",
                                        n=d["n"], how=f"Welch t interval; similar: within {SIMILAR_SPEED:.0%} of "
                                                      "learning's mean time"))
    out += _basic_on_the_snake(res)
    good = m.get("learning_above_random", {})
    k, n = sum(v["above"] for v in good.values()), sum(v["of"] for v in good.values())
    if n:
        w = stats.wilson(k, n)
        out.append(stats.comparison("Fig. 5: share of learning trials ending above random movement (mean + 2 sd)", 100.0,
                                    100 * w["rate"], 100 * w["lo"], 100 * w["hi"], effect=20.0, unit="%",
                                    paper_text=f"{PAPER_ALL_GOOD} of {PAPER_ALL_GOOD} =",
                                    n=n, how=f"Wilson; {k} of {n}; Fisher exact against {PAPER_ALL_GOOD} of "
                                             f"{PAPER_ALL_GOOD}: p = {stats.fisher(k, n, PAPER_ALL_GOOD, PAPER_ALL_GOOD):.2f}"))
    return out


def _basic_on_the_snake(res) -> list[dict]:
    basic, base = _finals(res, BASIC_ROBOT, "basic"), _finals(res, BASIC_ROBOT, "basic-random")
    lrn, rn = _finals(res, TABLE_SNAKE, "learning"), _finals(res, TABLE_SNAKE, "random")
    if not (basic and base and lrn and rn):
        return []
    d = stats.diff_ci(base, basic)
    effect = FAILS_SHARE * (sum(lrn) / len(lrn) - sum(rn) / len(rn))
    g = next(g for g in res["groups"] if g["robot"] == BASIC_ROBOT and g["condition"] == "basic")
    return [stats.comparison(
        "Fig. 5 text: the basic strategy (no gait table) fails on the snake (final velocity, basic learning minus "
        "random movement with the basic controller)", 0, d["mean"], d["lo"], d["hi"], claim="none", effect=effect,
        paper_text="fails to converge", unit="cm/s", n=d["n"],
        how=f"Welch t interval; fails: gain below {FAILS_SHARE:.0%} of the gait table's gain on the snake "
            f"({effect / FAILS_SHARE:.2f} cm/s); {g['upside_down_trials']} of {g['trials_done']} basic trials "
            "turned upside down")]


def table(res):
    m = res["metrics"]
    fv, per_it = m["final_velocity_cms"], m.get("final_distance_cm_per_iteration", {})
    rows = ["| robot | learning, cm/s (cm per iteration) | random | blind random search (ours) | paper |",
            "|---|---|---|---|---|"]
    for robot, c in fv.items():
        if robot == BASIC_ROBOT:
            continue
        paper = (f"learning {PAPER_MILLIPEDE3['learning']}, blind {PAPER_MILLIPEDE3['blind']} \"cm/sec\" "
                 "(most likely cm per iteration)" if robot == "atron-millipede3" else "not stated (better than random)")
        cells = [f"{ms_text(c.get(k), 2)} ({ms_text(per_it.get(robot, {}).get(k), 1)})" for k in ("learning", "random", "blind")]
        rows.append(f"| {robot} | {' | '.join(cells)} | {paper} |")
    good = m.get("learning_above_random", {})
    total = [sum(v["above"] for v in good.values()), sum(v["of"] for v in good.values())]
    each = ", ".join(f"{r}: {v['above']}/{v['of']}" for r, v in good.items())
    rows += ["", "| quantity | paper | measured | difference |", "|---|---|---|---|",
             f"| learning trials ending above random movement (mean + 2 sd) | {PAPER_ALL_GOOD} of {PAPER_ALL_GOOD} | "
             f"{total[0]} of {total[1]} ({each}) | {total[0] - total[1]} |"]
    basic = fv.get(BASIC_ROBOT)
    if basic:
        at = rows.index("")
        rows[at:at] = [
            "", f"The basic strategy (Algorithm 1, no gait table; `atron_basic`) on the same snake of full-turn "
            f"ATRON modules ({BASIC_ROBOT}): basic learning {ms_text(basic.get('basic'), 2)} cm/s, random movement "
            f"with its controller {ms_text(basic.get('basic-random'), 2)} cm/s."]
    for cond, paper in PAPER_MILLIPEDE3.items():
        got = ((per_it.get("atron-millipede3") or {}).get(cond) or {}).get("mean")
        v = ((fv.get("atron-millipede3") or {}).get(cond) or {}).get("mean")
        name = cond if cond == "learning" else "blind random search (ours)"
        rows.append(f"| millipede-3, {name}, cm per 7-s iteration (hypothesis: the paper's \"cm/sec\") | {paper} | "
                    f"{fmt(got, 1)} | {diff(got, paper, 1)} |")
        rows.append(f"| millipede-3, {name}, cm/s (the paper's unit taken literally) | {paper} | {fmt(v, 2)} | "
                    f"{diff(v, paper, 2)} |")
    return rows


def rows(res):
    m = res["metrics"]
    fv, per_it = m["final_velocity_cms"].get("atron-millipede3", {}), \
        m.get("final_distance_cm_per_iteration", {}).get("atron-millipede3", {})
    for cond, paper in PAPER_MILLIPEDE3.items():
        v = (fv.get(cond) or {}).get("mean")
        d = (per_it.get(cond) or {}).get("mean")
        d = d if d is not None else (v * PERIOD_S if v is not None else None)
        name = "learning" if cond == "learning" else "blind random search (ours; the authors' code has none)"
        yield f"fig5.millipede3.{cond}", f"Fig. 5: millipede-3, {name} (paper \"{paper} cm/sec\")", \
            f"{paper}", f"{fmt(v, 2)} cm/s = {fmt(d, 1)} cm per iteration"
    good = m.get("learning_above_random", {})
    yield "fig5.above-random", "Fig. 5: learning trials ending above random movement", \
        f"{PAPER_ALL_GOOD} of {PAPER_ALL_GOOD}", \
        f"{sum(v['above'] for v in good.values())} of {sum(v['of'] for v in good.values())}"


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
    out = [UNITS]
    path = root / ("fig5-quick" if quick else "fig5") / "results.json"
    if path.is_file():
        for key, quantity, paper, value in rows(json.loads(path.read_text())):
            if key.startswith("fig5.millipede3."):
                out.append(f"- {quantity}: measured {value}.")
    return out + [""]


def blind_note() -> str:
    """Searched in the authors' code: no blind random search."""
    return ("The authors' code at 84fea846 has no blind random search: its `RANDOM` strategies "
            "(`skills/SkillRandom.java`, `SkillQ` `RANDOM`) draw a new random action every "
            "iteration, i.e. random movement; `SkillPSO` is a particle swarm, `SkillSystematic` a "
            "scripted test. Our blind random search (best whole table replayed, a fresh random "
            "table with probability 0.2) is therefore ours, labelled so.")


# Paper V-C, "Some typical gaits found".
PAPER_GAITS = {
    "atron-snake7": "side-winding, a travelling wave down the chain; lifts parts of its body off the ground",
    "atron-millipede2": "trot: diagonally opposite legs move together",
    "atron-millipede3": "like millipede-2, each leg oscillating back and forward, no recognisable synchrony",
    "atron-quadrupedal-gt": "a back foot partly wheel, partly foot; side legs move back and forward; the front "
                            "leg only supports",
}
# Two legs on opposite sides (an xleg and a yleg) move together when their
# set-points mirror each other (the best-known gait turns xlegs and ylegs the
# opposite ways, trial.FORWARD): correlation over the table's rows <= -STEP.
STEP = 0.8


def _moving_text(g: dict) -> str:
    amp = gait.amplitude(g)
    still = [n for n, a in amp.items() if a == 0]
    return (f"{len(amp) - len(still)} of {len(amp)} modules move (swing {min(amp.values()):.0f}-"
            f"{max(amp.values()):.0f} deg){'; still: ' + ', '.join(still) if still else ''}")


def judge_gait(robot: str, g: dict) -> tuple[str, str]:
    """What trial 0's table shows, and whether it reads as the paper's words."""
    amp = gait.amplitude(g)
    what = _moving_text(g)
    if robot == "atron-snake7":
        k, n = gait.wave(g, g["modules"])
        lift = max(g.get("height_m", {}).values() or [0])
        what += (f"; neighbour pairs whose sequences are one same cyclic shift of each other (r >= {STEP}): {n} of "
                 f"{len(g['modules']) - 1}")
        if g.get("height_m"):
            what += f"; highest module {100 * lift:.1f} cm above the centre"
        return what, (f"travelling wave: yes (shift {k} row(s))" if n >= 4 else
                      f"no travelling wave (rule: >= 4 of 6 neighbour pairs shifted by one same number of rows, "
                      f"r >= {STEP}; {n})")
    if robot in ("atron-millipede2", "atron-millipede3"):
        legs = [n for n in g["modules"] if n.startswith(("xleg", "yleg"))]
        if robot == "atron-millipede3":
            moving = [n for n in legs if amp[n] > 0]
            return what, (f"every leg oscillates: {'yes' if len(moving) == len(legs) else 'no'} "
                          f"({len(moving)} of {len(legs)} legs)")
        pairs = {"diagonal": [("xleg0", "yleg1"), ("yleg0", "xleg1")], "same pair": [("xleg0", "yleg0"),
                 ("xleg1", "yleg1")], "same side": [("xleg0", "xleg1"), ("yleg0", "yleg1")]}
        r = {k: [gait.in_step(g, a, b) for a, b in v] for k, v in pairs.items()}
        what += "; leg correlations " + ", ".join(f"{k} {', '.join('still' if x is None else f'{x:+.2f}' for x in v)}"
                                                  for k, v in r.items())
        trot = all(x is not None and x <= -STEP for x in r["diagonal"])
        return what, (f"trot: {'yes' if trot else 'no'} (rule: both diagonal pairs move together, their set-points "
                      f"mirrored: r <= -{STEP})")
    if robot == "atron-quadrupedal-gt":
        along = g.get("along_m") or {}
        front, back = sorted(("y1", "y4"), key=lambda n: along.get(n, 0), reverse=True)
        what += f"; front leg {front} swings {amp[front]:.0f} deg, back {back} {amp[back]:.0f}, side y2 " \
                f"{amp['y2']:.0f}, y3 {amp['y3']:.0f}"
        ok = amp["y2"] > 0 and amp["y3"] > 0 and amp[front] < amp[back]
        return what, (f"{'yes' if ok else 'no'} (rule: both side legs move and the front leg, along the travel, "
                      "swings less than the back one)")
    return what, "-"


def gaits(folder: Path) -> list[str]:
    return gait.section(folder, PAPER_GAITS, judge_gait, "paper V-C, \"Some typical gaits found\"")


def fig5(res: dict):
    return plots.per_robot(res, "Fig. 5: gait tables on joint-limited ATRON")


FIGURES = {"fig5": fig5}
