"""The gait a gait-table trial learned, from its log: which modules move in
which phase (paper V-C, V-D: "Some typical gaits found").

Sweeps keep no logs, so `python -m sweep gait fig5 fig6` runs trial 0 of
each robot's learning condition again with its log kept (the same task as
the sweep's, so the same seed and spec; its velocities must equal the
committed record's byte for byte, or nothing is written), reads the log
(tools/lcm_log.py) and writes results/<sweep>/gaits/<robot>.json and the
sweep's picture results/<sweep>/<sweep>-gaits.png.  The report reads the
JSON files (experiments/fig5.py, fig6.py hold the paper's words).

The learned gait: every table entry's greedy set-point (its largest Q)
after the trial's last iteration.  A module moves into phase (row) r when
its set-point there differs from row r - 1's (cyclically: the table
repeats every iteration)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from . import spec as sp
from .records import final_velocity

CONDITION = "learning"
TRIAL = 0
FORMAT = 1   # of gaits/<robot>.json


class GaitError(sp.SpecError):
    """A rerun that does not reproduce its record, or a log without a gait table."""


def _setpoints(fmu: Path, controller: dict) -> tuple[list[float], int]:
    """The FMU's set-points (deg) and rows, as the experiment's controller
    parameters override its defaults (modelDescription.xml start values)."""
    from fmpy import read_model_description
    start = {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}
    value = {**{k: float(v) for k, v in start.items() if v is not None}, **controller}
    n, rows = int(value["setpoints"]), int(value["rows"])
    return [round(float(np.degrees(value[f"setpoint[{s + 1}]"])), 6) for s in range(n)], rows


def read(log: Path) -> dict:
    """The greedy gait table after the last iteration, with the walking
    direction and each module's place along it (POSES)."""
    import yaml

    from .trial import _lcm_log_module
    lcm_log = _lcm_log_module()
    info, last, poses = None, {}, []
    for _, ch, m in lcm_log.events(log, {"RUN_INFO", "LEARNER", "POSES"}):
        if ch == "RUN_INFO":
            info = m
        elif ch == "LEARNER":
            last[m.module] = m
        elif ch == "POSES":
            poses.append(m)
    if info is None or not last:
        raise GaitError(f"{log}: no RUN_INFO or no LEARNER message (fix: give the run.lcmlog of a gait-table run)")
    names = list(info.module_names)
    exp = yaml.safe_load(info.experiment_text) or {}
    setpoints, rows = _setpoints(sp.ROOT / info.fmu, exp.get("controller") or {})
    n_set = len(setpoints)
    table = []   # [module][row][actuator] greedy set-point, deg
    for i in range(len(names)):
        m = last.get(i)
        if m is None or m.n_q % (rows * n_set) or m.n_q != m.n_choices * n_set:
            raise GaitError(f"{log}: module {names[i]} logs no gait table of {rows} rows and {n_set} set-points "
                            "(fix: give the log of a gait-table run)")
        q = np.asarray(m.q).reshape(rows, m.n_choices // rows, n_set)
        table.append([[setpoints[int(np.argmax(q[r, k]))] for k in range(q.shape[1])] for r in range(rows)])
    out = {"format": FORMAT, "robot": Path(info.robot).stem, "seed": int(info.seed), "modules": names,
           "rows": rows, "setpoints_deg": setpoints, "last_iteration": max(m.iteration for m in last.values()),
           "table_deg": table}
    if poses:
        out.update(_placement(poses[-max(1, len(poses) // 10):], names))
    return out


def _placement(tail: list, names: list[str]) -> dict:
    """Over the last samples (the last 10 % of the run): the centre's
    horizontal travel (gravity is along -y), and each module's mean place
    along it (m, > 0: towards the front) and height above the robot's centre
    (m)."""
    d = np.array([tail[-1].com[0] - tail[0].com[0], tail[-1].com[2] - tail[0].com[2]])
    dist = float(np.hypot(*d))
    unit = d / dist if dist > 0 else np.zeros(2)
    along, height = {n: [] for n in names}, {n: [] for n in names}
    for m in tail:
        for mp in m.modules:
            p = np.mean(np.asarray(mp.position), axis=0)
            along[names[mp.module]].append(float(np.dot(np.array([p[0] - m.com[0], p[2] - m.com[2]]), unit)))
            height[names[mp.module]].append(float(p[1] - m.com[1]))
    mean = lambda xs: round(float(np.mean(xs)), 4) if xs else None  # noqa: E731
    return {"travel_m": round(dist, 4), "along_m": {n: mean(v) for n, v in along.items()},
            "height_m": {n: mean(v) for n, v in height.items()}}


def moves(g: dict) -> dict[str, list[int]]:
    """Per module, the rows (1-based) into which any of its joints moves."""
    out = {}
    for name, t in zip(g["modules"], g["table_deg"]):
        rows = len(t)
        out[name] = [r + 1 for r in range(rows) if t[r] != t[r - 1]]
    return out


def amplitude(g: dict) -> dict[str, float]:
    """Per module, its largest joint's swing over the table (deg)."""
    return {name: float(max(np.ptp(np.asarray(t, dtype=float), axis=0)))
            for name, t in zip(g["modules"], g["table_deg"])}


def _seq(g: dict, name: str, joint: int) -> np.ndarray:
    return np.array([row[joint] for row in g["table_deg"][g["modules"].index(name)]], dtype=float)


def lag(g: dict, a: str, b: str, joint: int = 0) -> tuple[int, float] | None:
    """The cyclic shift (rows) that best carries module a's sequence of
    `joint` onto b's (b at row r + shift does most like what a does at row
    r), with the correlation it reaches (1: exactly); the smallest shift of
    the best; None if either module's joint is still."""
    sa, sb = _seq(g, a, joint), _seq(g, b, joint)
    if np.ptp(sa) == 0 or np.ptp(sb) == 0:
        return None
    r = [float(np.corrcoef(np.roll(sa, k), sb)[0, 1]) for k in range(len(sa))]
    k = int(np.argmax(np.round(r, 9)))
    return k, round(r[k], 2)


def in_step(g: dict, a: str, b: str, joint: int = 0) -> float | None:
    """How far two modules' sequences of `joint` move together: their
    correlation over the rows (+1 in step, -1 mirrored); None if either is
    still."""
    sa, sb = _seq(g, a, joint), _seq(g, b, joint)
    if np.ptp(sa) == 0 or np.ptp(sb) == 0:
        return None
    return round(float(np.corrcoef(sa, sb)[0, 1]), 2)


def wave(g: dict, chain: list[str], joint: int = 0, step: float = 0.8) -> tuple[int | None, int]:
    """A travelling wave down the chain: the commonest nonzero shift among
    the neighbour pairs whose best shift (lag) reaches correlation >= step,
    and how many of the len(chain) - 1 pairs have it."""
    shifts = [x[0] for x in (lag(g, a, b, joint) for a, b in zip(chain, chain[1:])) if x and x[1] >= step]
    counts = {k: shifts.count(k) for k in set(shifts) - {0}}
    if not counts:
        return None, 0
    best = max(sorted(counts), key=counts.get)
    return best, counts[best]


def moving(g: dict) -> list[str]:
    """The modules with a joint whose set-point changes over the table."""
    return [n for n, a in amplitude(g).items() if a > 0]


def load(root: Path, tag: str) -> dict[str, dict]:
    """The gaits kept for a sweep, by robot."""
    return {p.stem: json.loads(p.read_text()) for p in sorted((root / tag / "gaits").glob("*.json"))}


def section(folder: Path, paper: dict[str, str], judge, where: str) -> list[str]:
    """The report's table of the gaits kept in folder/gaits: per robot the
    paper's words, what trial 0 learned and whether it reads as the paper's
    words by the rule judge(robot, gait) -> (what it learned, verdict)."""
    gaits = load(folder.parent, folder.name)
    if not gaits:
        return []
    rows = [f"### The gaits learned (trial {TRIAL} of each robot, from its log)", "",
            f"Trial {TRIAL} of each robot's learning condition run again with its log kept (`python -m sweep gait "
            f"{folder.name} --logs DIR`; same seed, its velocities equal the committed record's byte for byte); the "
            "gait is every table entry's greedy set-point after the last iteration "
            f"([{folder.name}-gaits.png]({folder.name}/{folder.name}-gaits.png)). One trial per robot: it shows "
            f"what a gait looks like, it does not measure how typical it is. The paper's words: {where}.", "",
            "| robot | paper | trial 0 learned | as the paper says? (rule) |", "|---|---|---|---|"]
    for robot, g in gaits.items():
        what, verdict = judge(robot, g)
        rows.append(f"| {robot} | {paper.get(robot, '-')} | {what} | {verdict} |")
    return rows + [""]


def figure(gaits: dict[str, dict], text: str):
    """One panel per robot: modules down, phases (rows) across, each cell
    the greedy set-point (colour and degrees); a bar marks where a module
    moves into the phase."""
    from .plots import plt
    lines = [len(g["modules"]) * len(g["table_deg"][0][0]) for g in gaits.values()]
    fig, axes = plt.subplots(len(gaits), 1, figsize=(7, 0.6 + sum(0.9 + 0.17 * n for n in lines)), squeeze=False,
                             gridspec_kw={"height_ratios": [3 + n for n in lines]})
    for ax, (robot, g) in zip(axes[:, 0], gaits.items()):
        n_act, rows = len(g["table_deg"][0][0]), g["rows"]
        labels, grid = [], []
        for name, t in zip(g["modules"], g["table_deg"]):
            for k in range(n_act):
                labels.append(name if n_act == 1 else f"{name} j{k + 1}")
                grid.append([t[r][k] for r in range(rows)])
        grid = np.asarray(grid)
        top = max(abs(v) for v in g["setpoints_deg"]) or 1
        ax.imshow(grid, cmap="coolwarm", vmin=-top, vmax=top, aspect="auto")
        for i in range(grid.shape[0]):
            for r in range(rows):
                ax.text(r, i, f"{grid[i, r]:+.0f}", ha="center", va="center", fontsize=6)
                if grid[i, r] != grid[i, r - 1]:
                    ax.plot([r - 0.5, r - 0.5], [i - 0.45, i + 0.45], color="k", lw=1.5)
        ax.set_yticks(range(len(labels)), labels, fontsize=6)
        ax.set_xticks(range(rows), [f"phase {r + 1}" for r in range(rows)], fontsize=6)
        ax.set_title(f"{robot}, trial {g['trial']} (seed {g['seed']}): {g['outcome']}, final velocity "
                     f"{g['final_velocity_cms']:.2f} cm/s\ngreedy set-points after iteration {g['last_iteration']} "
                     "(deg, relative to the module's pose)", fontsize=7)
    fig.suptitle(text + " (| = the module moves into that phase)", fontsize=8)
    fig.tight_layout()
    return fig


def _reran(folder: Path, spec_hash: str) -> dict | None:
    """An earlier rerun's record in scratch, if it has its log."""
    from .trial import read_record
    return read_record(folder, spec_hash) if (folder / "run.lcmlog").is_file() else None


def rerun(name: str, root: Path, scratch: Path, robots: list[str] | None = None, quick: bool = False) -> list[Path]:
    """Trial 0 of the sweep's learning condition on each robot, again, with
    its log in scratch/<tag>/<robot>/ (a rerun already there is read, not run
    again); checked against the committed record, then its gait kept under
    root/<tag>/gaits/ and the sweep's picture drawn."""
    from . import plots, runner
    from .trial import run_trial
    sweep = sp.load(name, quick)
    out = []
    for g in runner.groups_of(sweep, root, keep_logs=True):
        stem = Path(g.robot).stem
        if g.cond.label != CONDITION or (robots and stem not in robots):
            continue
        kept = g.folder(root, TRIAL) / "trial.json"
        if TRIAL not in g.records:
            raise GaitError(f"{kept}: no record of trial {TRIAL} under today's spec (fix: run the sweep first)")
        task = {**g.task(root, TRIAL, True), "folder": str(scratch / sweep.tag / stem)}
        rec = _reran(Path(task["folder"]), task["spec_hash"])
        if rec is None:  # not run yet into scratch (or not to its end, or under another spec)
            shutil.rmtree(task["folder"], ignore_errors=True)
            rec = run_trial(task)
        want = json.dumps(g.records[TRIAL]["velocity_mps"])
        if json.dumps(rec["velocity_mps"]) != want or rec["outcome"] != g.records[TRIAL]["outcome"]:
            raise GaitError(f"{task['folder']}: the rerun of {task['id']} does not reproduce {kept} (its "
                            "velocities or outcome differ): no gait is kept (fix: rebuild sim_host and the FMUs "
                            "of the commit that ran the record)")
        gait = read(Path(task["folder"]) / "run.lcmlog")
        gait.update(trial=TRIAL, outcome=rec["outcome"], iterations=rec["iterations"],
                    final_velocity_cms=round(final_velocity(rec["velocity_mps"]), 4),
                    reproduces=kept.relative_to(root).as_posix())
        path = root / sweep.tag / "gaits" / f"{stem}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(gait, indent=1, sort_keys=True) + "\n")
        out.append(path)
    gaits = load(root, sweep.tag)
    if gaits:
        fig = figure(gaits, f"{sweep.title}: the gaits learned in trial {TRIAL}")
        png = root / sweep.tag / f"{sweep.tag}-gaits.png"
        fig.savefig(png, dpi=110, metadata={"Software": None})
        plots.plt.close(fig)
        out.append(png)
    return out
