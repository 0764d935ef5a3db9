"""Fig. 6 (paper V-D): gait tables on M-TRAN (caterpillar, mini walker,
walker); final velocity and how often the walkers fall over."""
from __future__ import annotations

from pathlib import Path

from .. import gait, plots, stats
from ..records import rate
from ..text import ms as ms_text, pct

PAPER_FALL = {"mtran-mini-walker": 0.23, "mtran-caterpillar": 0.08, "mtran-walker": 0.47}
PERIOD_S = 1.5                        # the fig6 experiments' T
PAPER_COMPLETED = 10                  # "based on 10 completed trials per robot": the falls' counts follow
FALL_EFFECT = 20.0                    # percentage points: the smallest fall-rate difference called a difference


def metrics(groups, objs, sweep) -> dict:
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
               "fall_rate": rate(outcomes.count("fell"), len(outcomes)),
               "tilt_fell": n_tilt, "fall_rate_tilt": rate(n_tilt, len(trials)),
               "authors_fell": n_auth if known else None, "authors_known": len(known),
               "fall_rate_authors": rate(n_auth, len(known)),
               "final_velocity_cms": g["final_velocity_cms"],
               "final_distance_cm_per_iteration": g["final_distance_cm_per_iteration"]}
        if g["condition"] == "learning":
            row["paper_fall_rate"] = PAPER_FALL.get(g["robot"])
        out.setdefault(g["robot"], {})[g["condition"]] = row
    return {"robots": out}


def _finals(res, robot, cond) -> list[float]:
    g = next((g for g in res["groups"] if g["robot"] == robot and g["condition"] == cond), None)
    return [t["final_velocity_cms"] for t in g["trials"] if t["outcome"] == "completed"] if g else []


def comparisons(res) -> list[dict]:
    """Fall rates against the paper's (Wilson; Fisher's exact test against
    its counts: k falls with 10 completed trials, k / (10 + k) nearest its
    percentage), and learning against random movement."""
    out = []
    for robot, c in res["metrics"]["robots"].items():
        lr = c.get("learning") or {}
        paper = PAPER_FALL.get(robot)
        if paper is not None and lr.get("trials_run"):
            k, n = lr["fell"], lr["trials_run"]
            w = stats.wilson(k, n)
            pc = stats.counts_from_percent(100 * paper, PAPER_COMPLETED)
            counts = f"{pc['k']} of {pc['n']}" + ("" if pc["exact"] else f" ({pc['pct_of_counts']:.0f} %, the nearest count)")
            out.append(stats.comparison(f"Fig. 6: {robot}, share of learning trials ended by a fall", 100 * paper,
                                        100 * w["rate"], 100 * w["lo"], 100 * w["hi"], effect=FALL_EFFECT, unit="%",
                                        paper_text=f"{100 * paper:.0f}", n=n,
                                        how=f"Wilson; {k} of {n}; paper's counts {counts}; Fisher exact p = "
                                            f"{stats.fisher(k, n, pc['k'], pc['n']):.2f}"))
        lrn, rn = _finals(res, robot, "learning"), _finals(res, robot, "random")
        if lrn and rn:
            d = stats.diff_ci(rn, lrn)
            out.append(stats.comparison(f"Fig. 6: {robot}, learning beats random movement (final velocity, learning "
                                        "minus random, completed trials)", 0, d["mean"], d["lo"], d["hi"],
                                        claim="rise", paper_text="yes", unit="cm/s", n=d["n"],
                                        how="Welch t interval of the difference"))
    return out


def table(res):
    rows = ["| robot | fall-over rate, paper | ended by a fall (fell / trials run) | tilt test | authors' test | "
            "learning, cm/s (cm per 1.5-s iteration) | random |",
            "|---|---|---|---|---|---|---|"]
    for robot, c in res["metrics"]["robots"].items():
        lr, rn = c.get("learning", {}), c.get("random") or {}
        auth = (f"{pct(lr.get('fall_rate_authors'))} ({lr.get('authors_fell')} / {lr.get('authors_known')})"
                if lr.get("authors_known") else "not recorded" if robot != "mtran-caterpillar" else "none (the authors' code has none)")
        rows.append(f"| {robot} | {pct(lr.get('paper_fall_rate'))} | {pct(lr.get('fall_rate'))} "
                    f"({lr.get('fell', 0)} / {lr.get('trials_run', 0)}) | {pct(lr.get('fall_rate_tilt'))} | {auth} | "
                    f"{ms_text(lr.get('final_velocity_cms'), 2)} ({ms_text(lr.get('final_distance_cm_per_iteration'), 1)}) | "
                    f"{ms_text(rn.get('final_velocity_cms'), 2)} ({ms_text(rn.get('final_distance_cm_per_iteration'), 1)}) |")
    return rows


def rows(res):
    for robot, c in res["metrics"]["robots"].items():
        lr = c.get("learning", {})
        paper = pct(PAPER_FALL.get(robot))
        got = f"{pct(lr.get('fall_rate'))} ended by a fall ({lr.get('fell', 0)} / {lr.get('trials_run', 0)})"
        if lr.get("fall_rate_tilt") is not None:
            got += f"; tilt test {pct(lr['fall_rate_tilt'])}"
        if lr.get("authors_known"):
            got += f"; authors' test {pct(lr.get('fall_rate_authors'))}"
        yield f"fig6.{robot}.falls", f"Fig. 6: {robot} falls over while learning", paper, got
        v = lr.get("final_velocity_cms") or {}
        d = lr.get("final_distance_cm_per_iteration") or {}
        if d.get("mean") is None and v.get("mean") is not None:
            d = {"mean": v["mean"] * PERIOD_S, "std": v["std"] * PERIOD_S}
        yield f"fig6.{robot}.velocity", f"Fig. 6: {robot} learning, final velocity", "curve only", \
            f"{ms_text(v, 2)} cm/s = {ms_text(d, 1)} cm per 1.5-s iteration"


def _falls_note(res: dict, robot: str) -> str:
    """The fall rates of the robot's learning trials, both tests."""
    lr = (res["metrics"].get("robots", {}).get(robot) or {}).get("learning")
    if not lr:
        return ""
    text = f"fell (ended the trial) {pct(lr.get('fall_rate'))} of {lr['trials_run']}"
    if lr.get("fall_rate_tilt") is not None:
        text += f"; tilt test {pct(lr['fall_rate_tilt'])}"
    if lr.get("authors_known"):
        text += f"; authors' test {pct(lr.get('fall_rate_authors'))}"
    if lr.get("paper_fall_rate") is not None:
        text += f"; paper {pct(lr['paper_fall_rate'])}"
    return f"  [learning: {text}]"


# Paper V-D, "Some typical learned gaits".
PAPER_GAITS = {
    "mtran-mini-walker": "hopping; two modules produce the movement, two create stability",
    "mtran-caterpillar": "a horizontal travelling wave down the chain, or head and tail pushing on the ground",
    "mtran-walker": "relatively short steps; in one example trial three legs produce movement, the fourth is "
                    "kept lifted in front",
}
WALKER_LEGS = ["x2", "y2", "z2", "o2"]   # robots/README.md: the ring x1, y1, z1, o1 and one leg on each


def judge_gait(robot: str, g: dict) -> tuple[str, str]:
    """What trial 0's table shows (both joints of every module), and
    whether it reads as the paper's words."""
    amp = gait.amplitude(g)
    moving = gait.moving(g)
    what = f"{len(moving)} of {len(amp)} modules move ({', '.join(moving) or 'none'})"
    if robot == "mtran-mini-walker":
        return what, f"two move, two hold: {'yes' if len(moving) == 2 else 'no'} (rule: exactly 2 modules move)"
    if robot == "mtran-caterpillar":
        chain = g["modules"]
        waves = [gait.wave(g, chain, j) for j in range(len(g["table_deg"][0][0]))]
        best = max(waves, key=lambda w: w[1])
        ends = sorted(amp, key=amp.get, reverse=True)[:2]
        what += (f"; neighbour pairs shifted by one same number of rows (r >= 0.8): "
                 f"{', '.join(f'joint {j + 1} {n} of {len(chain) - 1}' for j, (_, n) in enumerate(waves))}"
                 f"; widest swings {', '.join(ends)}")
        wave_ok, ends_ok = best[1] >= 3, set(ends) == {chain[0], chain[-1]}
        return what, (f"{'travelling wave' if wave_ok else 'head and tail push' if ends_ok else 'neither'} "
                      "(rule: wave = >= 3 of 5 neighbour pairs shifted by one same number of rows, r >= 0.8, on a joint; "
                      "push = head and tail swing widest)")
    if robot == "mtran-walker":
        legs = [n for n in WALKER_LEGS if n in amp]
        mv = [n for n in legs if amp[n] > 0]
        h = g.get("height_m") or {}
        still = [n for n in legs if amp[n] == 0]
        what += f"; legs moving {len(mv)} of {len(legs)}; mean leg swing {sum(amp[n] for n in legs) / len(legs):.0f} deg"
        if h:
            what += "; leg heights above the centre " + ", ".join(f"{n} {100 * h[n]:+.1f} cm" for n in legs)
        lifted = bool(still) and h and max(legs, key=lambda n: h[n]) in still
        return what, (f"three legs move, the fourth lifted: {'yes' if len(mv) == 3 and lifted else 'no'} "
                      "(rule: 3 legs move and the still one is the highest; the paper's \"one example trial\")")
    return what, "-"


def gaits(folder: Path) -> list[str]:
    return gait.section(folder, PAPER_GAITS, judge_gait, "paper V-D, \"Some typical learned gaits\"")


def fig6(res: dict):
    return plots.per_robot(res, "Fig. 6: gait tables on M-TRAN (completed trials)", _falls_note)


FIGURES = {"fig6": fig6}
