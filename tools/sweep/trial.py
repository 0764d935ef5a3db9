"""One trial: a real sim_host run into its own folder, then its record.

Runs on a Dask worker.  sim_host writes run.lcmlog and summary.json
atomically; this function then writes timing.json and, last and atomically,
trial.json, the file whose presence (with the right spec hash) makes the
trial count.  Nothing here depends on which worker runs it.
"""
from __future__ import annotations

import ctypes
import functools
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SIM_HOST = Path(os.environ.get("SIM_HOST", ROOT / "build" / "bin" / "sim_host"))
ENDED = {0: "completed", 3: "ended early"}
HOME_STOP, RIGHT_ROTATE, LEFT_ROTATE = 0, 1, 2
# The best-known millipede gait (robots/gaits/millipede-best.yaml): xleg
# joints turn +60 deg/s (LeftRotate), yleg -60 deg/s (RightRotate).  Walking
# the other way is the mirror; either direction counts as locomotion.
FORWARD = {"xleg": LEFT_ROTATE, "yleg": RIGHT_ROTATE}
BACKWARD = {"xleg": RIGHT_ROTATE, "yleg": LEFT_ROTATE}


class TrialError(RuntimeError):
    """sim_host refused or failed the trial; the message carries its stderr."""


class TrialInterrupted(RuntimeError):
    """sim_host was stopped by a signal: no result, the trial runs again."""


def _die_with_parent():
    """A sim_host whose worker dies must stop too (it leaves .part files)."""
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def write_json_atomic(path: Path, obj) -> None:
    part = path.with_name(path.name + ".part")
    part.write_text(json.dumps(obj, indent=1, sort_keys=True) + "\n")
    os.replace(part, path)


def read_record(folder: Path, want_hash: str) -> dict | None:
    """The trial's record if it is complete and made from the current spec."""
    try:
        rec = json.loads((folder / "trial.json").read_text())
    except (OSError, ValueError):
        return None
    return rec if rec.get("spec_hash") == want_hash else None


@functools.cache
def sim_host_version() -> str:
    """What built the sim_host that runs the trials (`git describe`), for
    the record: trial records are matched by their inputs, not the code."""
    out = subprocess.run([str(SIM_HOST), "--version"], capture_output=True, text=True).stdout.split()
    return out[1] if len(out) == 2 else "unknown"


# The machine-speed reference: microseconds per physics step of a fixed
# robot with frozen settings (ussr-legacy never changes), measured once per
# process, so trial times from machines of different speed normalise to one
# figure (report.estimate).
REFERENCE = ("robots/atron-millipede-L08.yaml", "ussr-legacy", 2000)


@functools.cache
def reference_us_per_step() -> float | None:
    robot, profile, steps = REFERENCE
    out = subprocess.run([str(SIM_HOST), "--bench-step", robot, "--profile", profile, "--steps", str(steps)],
                         cwd=ROOT, capture_output=True, text=True).stdout
    for word, value in zip(out.split(), out.split()[1:]):
        if word == "us_per_step":
            return float(value)
    return None


def reference_record() -> dict:
    robot, profile, steps = REFERENCE
    return {"us_per_step": reference_us_per_step(), "robot": robot, "profile": profile, "steps": steps}


def run_trial(task: dict) -> dict:
    folder = Path(task["folder"])
    folder.mkdir(parents=True, exist_ok=True)
    for stale in ("trial.json", "timing.json"):
        (folder / stale).unlink(missing_ok=True)
    # Without trial.json the folder holds at most an unfinished attempt:
    # sim_host may replace it.
    cmd = [str(SIM_HOST), "--experiment", task["experiment_file"], "--robot", task["robot"],
           "--seed", str(task["seed"]), "--poses-every", str(task["poses_every"]), "--out", str(folder),
           "--overwrite", "--quiet"]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, preexec_fn=_die_with_parent)
    wall = time.monotonic() - t0
    if proc.returncode < 0 or proc.returncode == 130:
        raise TrialInterrupted(f"{task['id']}: sim_host stopped by a signal")
    if proc.returncode not in ENDED:
        raise TrialError(f"{task['id']}: sim_host exit {proc.returncode}: {' '.join(cmd)}\n{proc.stderr.strip()}")
    summary = json.loads((folder / "summary.json").read_text())
    rec = _record(task, summary)
    if task.get("legs"):
        rec["legs"] = leg_fractions(folder / "run.lcmlog", summary["iterations"])
    write_json_atomic(folder / "timing.json", {"wall_s": round(wall, 3), "host": socket.gethostname(),
                                               "sim_host": sim_host_version(), "reference": reference_record()})
    write_json_atomic(folder / "trial.json", rec)
    if not task.get("keep_logs", True):
        (folder / "run.lcmlog").unlink(missing_ok=True)
    return rec


FALL_KEYS = ("stop_on_fall", "authors_fall_count", "authors_fell", "tilt_fell_at_s", "upside_down_s",
             "upside_down_episodes")


def _record(task: dict, summary: dict) -> dict:
    if summary["seed"] != task["seed"]:
        raise TrialError(f"{task['id']}: summary seed {summary['seed']} is not the task's {task['seed']}")
    return {
        "id": task["id"], "sweep": task["sweep"], "condition": task["condition"],
        "robot": task["robot"], "trial": task["trial"], "seed": task["seed"],
        "quick": task["quick"], "spec_hash": task["spec_hash"],
        "outcome": summary["outcome"], "iterations": summary["iterations"],
        "period_s": summary["period_s"], "failed_modules": summary["failed_modules"],
        "velocity_mps": summary["velocity_mps"],
        "reconfigurations": summary.get("reconfigurations", []),
        # the fall watch (sim_host/cosim/cs_falls.h); absent from older summaries
        **{k: summary.get(k) for k in FALL_KEYS},
    }


def _lcm_log_module():
    sys.path.insert(0, str(ROOT / "build" / "lcm_gen" / "python"))
    sys.path.insert(0, str(ROOT / "tools"))
    import lcm_log  # noqa: E402
    return lcm_log


def leg_fractions(log: Path, iterations: int) -> dict:
    """Per iteration k (state after learning from iterations < k), the
    fraction of leg modules whose greedy action (the unique largest Q) turns
    them the right way for their side, for each walking direction."""
    lcm_log = _lcm_log_module()
    names, greedy = [], None
    for _, ch, m in lcm_log.events(log):
        if ch == "RUN_INFO":
            names = list(m.module_names)
            greedy = np.full((iterations + 1, len(names)), -2, dtype=np.int8)  # -2: not logged
        elif ch == "LEARNER" and 0 <= m.iteration <= iterations:
            q = np.asarray(m.q)
            best = np.flatnonzero(q == q.max())
            greedy[m.iteration, m.module] = best[0] if len(best) == 1 else -1  # a tie: no learned action
    for k in range(1, iterations + 1):  # a module logs only when it starts an iteration
        missing = greedy[k] == -2
        greedy[k, missing] = greedy[k - 1, missing]
    legs = [(i, n) for i, n in enumerate(names) if n.startswith(("xleg", "yleg"))]
    if not legs:
        raise TrialError(f"{log}: no leg modules (xleg*, yleg*) in RUN_INFO")
    out = {}
    for label, want in (("forward", FORWARD), ("backward", BACKWARD)):
        right = np.stack([greedy[:, i] == want[n[:4]] for i, n in legs], axis=1)
        out[label] = [round(float(f), 4) for f in right.mean(axis=1)]
    out["n_legs"] = len(legs)
    return out
