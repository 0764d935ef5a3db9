#!/usr/bin/env python3
"""The fault of Fig. 3, validated before it is used: what holding one module
costs a frozen learned quadruped gait (issue 28, item 2).

1. Learning: the Fig. 3 learning experiment (tools/experiments/fig3-learning.yaml)
   up to the iteration of its fault (its fault and reactivation left out),
   seeds 1..N: the crawler learns, reconfigures into the quadruped by the
   sequence and learns on.  Each module's greedy action is the largest of its
   learned Q values at the last iteration boundary (LEARNER records).
2. Frozen: rc_frozen (tools/reconf/rc_frozen.c) runs the same sequence in the
   same physics and then plays those greedy actions, without learning or
   exploration, for WARMUP + ITERATIONS iterations: once untouched, then with
   each module in turn held at each angle, as the experiment's fault holds it.

Writes the raw velocities (m/s) as JSON; the intervals and the table are
made from it by tools/sweep/experiments/fig3.py (results/REPORT.md).

The learning runs are kept in --work (default runs/fig3-ablation) and
reused when their experiment is the same.  Each sim_host and rc_frozen runs
in its own session, as the sweep runs its trials.

Usage: ablation.py OUT.json [--seeds 10] [--angles 90,0,180] [--jobs 2] [--work DIR]
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import lcm_log  # noqa: E402

EXPERIMENT = ROOT / "tools" / "experiments" / "fig3-learning.yaml"
SIM_HOST = ROOT / "build" / "bin" / "sim_host"
FROZEN = ROOT / "build" / "bin" / "rc_frozen"
WARMUP, ITERATIONS = 2, 20


def learning_experiment(work: Path) -> tuple[Path, dict]:
    """The Fig. 3 learning experiment cut at its fault, paths made absolute."""
    doc = yaml.safe_load(EXPERIMENT.read_text())
    here = EXPERIMENT.parent
    fault = next(e for e in doc["events"] if "fault" in e)
    seq = next(e for e in doc["events"] if "sequence" in e)
    doc["robot"] = str((here / doc["robot"]).resolve())
    doc["fmu"] = str((here / doc["fmu"]).resolve())
    seq["sequence"] = str((here / seq["sequence"]).resolve())
    doc["events"] = [seq]
    doc["iterations"] = fault["iteration"]
    path = work / "learning.yaml"
    text = yaml.safe_dump(doc, sort_keys=False)
    if not path.is_file() or path.read_text() != text:
        for old in work.glob("seed-*/summary.json"):
            old.unlink()  # another experiment: its runs are not reused
        path.write_text(text)
    return path, {"robot": doc["robot"], "sequence": seq["sequence"], "profile": doc["profile"],
                  "fault": fault, "learn_iterations": doc["iterations"]}


def greedy(log: Path, n_mod: int) -> str:
    last = {}
    for _, _, m in lcm_log.events(log, {"LEARNER"}):
        last[m.module] = m
    acts = []
    for i in range(n_mod):
        q = list(last[i].q)
        acts.append(str(q.index(max(q))))
    return "".join(acts)


def learn(exp: Path, seed: int, work: Path, n_mod: int) -> dict:
    out = work / f"seed-{seed}"
    if not (out / "summary.json").is_file():
        subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--seed", str(seed), "--quiet",
                        "--out", str(out), "--overwrite"], check=True, stdout=subprocess.DEVNULL,
                       start_new_session=True)
    v = json.loads((out / "summary.json").read_text())["velocity_mps"]
    return {"seed": seed, "actions": greedy(out / "run.lcmlog", n_mod),
            "learning_last20_mps": sum(v[-20:]) / 20}


def frozen(info: dict, actions: str, held: tuple[str, float] | None) -> float:
    cmd = [str(FROZEN), info["robot"], info["sequence"], info["profile"], actions,
           str(WARMUP), str(ITERATIONS)]
    if held:
        cmd += [held[0], f"{held[1]:g}"]
    r = subprocess.run(cmd, check=True, capture_output=True, text=True, start_new_session=True)
    return float(r.stdout)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--angles", default="90,0,180")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "fig3-ablation")
    a = ap.parse_args()
    angles = [float(x) for x in a.angles.split(",")]
    for exe in (SIM_HOST, FROZEN):
        if not exe.exists():
            sys.exit(f"ablation.py: error: {exe.relative_to(ROOT)} is missing (fix: make -j2 sim_host {FROZEN.relative_to(ROOT)})")
    names = [m["name"] for m in yaml.safe_load((ROOT / "robots" / "atron-crawler.yaml").read_text())["modules"]]
    a.work.mkdir(parents=True, exist_ok=True)
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        exp, info = learning_experiment(a.work)
        gaits = list(pool.map(lambda s: learn(exp, s, a.work, len(names)), range(1, a.seeds + 1)))
        jobs = {}
        for g in gaits:
            jobs[(g["seed"], None)] = pool.submit(frozen, info, g["actions"], None)
            for m in names:
                for ang in angles:
                    jobs[(g["seed"], (m, ang))] = pool.submit(frozen, info, g["actions"], (m, ang))
        for g in gaits:
            g["frozen_mps"] = jobs[(g["seed"], None)].result()
            g["held_mps"] = {m: {f"{ang:g}": jobs[(g["seed"], (m, ang))].result() for ang in angles}
                             for m in names}
    rel = lambda p: os.path.relpath(p, ROOT)  # noqa: E731
    doc = {"command": "tools/reconf/ablation.py " + " ".join(sys.argv[1:]),
           "experiment": rel(EXPERIMENT), "robot": rel(info["robot"]),
           "sequence": rel(info["sequence"]), "profile": info["profile"],
           "fault": {"module": info["fault"]["fault"], "angle_deg": info["fault"]["angle_deg"]},
           "learn_iterations": info["learn_iterations"], "warmup": WARMUP,
           "iterations": ITERATIONS, "angles_deg": [f"{x:g}" for x in angles],
           "modules": names, "gaits": gaits}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {a.out}: {len(gaits)} gaits x (1 + {len(names)} x {len(angles)}) frozen runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
