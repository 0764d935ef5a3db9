"""One trial: a real sim_host run into its own folder, then its record.

Runs on a Dask worker.  sim_host writes run.lcmlog and summary.json
atomically; this function then writes timing.json and, last and atomically,
trial.json, the file whose presence (with the right spec hash) makes the
trial count.  Nothing here depends on which worker runs it.

A trial whose sim_host crashes (a signal, or an FMU that ends the process)
or runs past its wall-time limit (its process group is killed) is a failed
trial, recorded as `crashed` or `timed_out` with the reason and the tail of
its stderr; its run.lcmlog.part stays.  It counts as run: the sweep goes on
and runs it again only when asked (`--rerun-failed`).  A trial stopped by
SIGINT, SIGTERM or SIGHUP is interrupted instead: no record, it runs again.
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

from .spec import SIM_HOST

ROOT = Path(__file__).resolve().parents[2]
ENDED = {0: "completed", 3: "ended early"}
EXIT_FMU_HUNG, EXIT_FMU_EXITED, EXIT_FMU_SIGNAL = 4, 5, 6  # sim_host/cosim/cs_watchdog.h
FAILED = ("crashed", "timed_out")              # outcomes of a failed trial
STOPPED = (signal.SIGINT, signal.SIGTERM)  # from outside the trial: an interruption, not a crash
STDERR_TAIL = 2000                             # characters kept in the record
POLL_S = 0.5                                   # how often a running trial asks whether it is still wanted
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
    """A sim_host whose worker dies must stop too, even when its FMU
    ignores SIGTERM and SIGINT: SIGKILL (its .part files stay)."""
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _cancelled() -> bool:
    """Whether the sweep no longer wants this trial: on a Dask worker, its
    task was cancelled or released (the sweep was stopped, or its client
    is gone); False outside a worker.  Dask cannot stop a running task, so
    the trial asks, and kills its sim_host."""
    try:
        from distributed.worker import get_worker, thread_state
        ts = get_worker().state.tasks.get(thread_state.key)
    except (ImportError, ValueError, AttributeError):
        return False
    return ts is None or ts.state in ("cancelled", "released", "forgotten")


def write_json_atomic(path: Path, obj) -> None:
    """path, complete or not at all: a failed write (a full disk) leaves
    neither path nor a .part behind."""
    part = path.with_name(path.name + ".part")
    try:
        part.write_text(json.dumps(obj, indent=1, sort_keys=True) + "\n")
        os.replace(part, path)
    except OSError:
        part.unlink(missing_ok=True)
        raise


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
# robot with frozen settings (ussr-legacy never changes), measured before
# every trial (0.3-0.6 s), while the other workers run theirs, so trial
# times from machines of different speed, or from one virtual machine whose
# speed drifts within a session, normalise to one figure (report.estimate
# measures it here under the same load).
REFERENCE = ("robots/atron-millipede-L08.yaml", "ussr-legacy", 2000)


def reference_command() -> list[str]:
    robot, profile, steps = REFERENCE
    return [str(SIM_HOST), "--bench-step", robot, "--profile", profile, "--steps", str(steps)]


def parse_us_per_step(out: str) -> float | None:
    """us_per_step from `sim_host --bench-step`'s line, None if it has none."""
    words = out.split()
    for word, value in zip(words, words[1:]):
        if word == "us_per_step":
            return float(value)
    return None


def reference_us_per_step() -> float | None:
    out = subprocess.run(reference_command(), cwd=ROOT, capture_output=True, text=True).stdout
    return parse_us_per_step(out)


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
    reference = reference_record()
    cmd = [str(SIM_HOST), "--experiment", task["experiment_file"], "--robot", task["robot"],
           "--seed", str(task["seed"]), "--poses-every", str(task["poses_every"]), "--out", str(folder),
           "--overwrite", "--quiet"]
    t0 = time.monotonic()
    rc, stderr, timed_out = _run_limited(cmd, task["limit_s"])
    wall = time.monotonic() - t0
    failure = _failure(task, cmd, rc, stderr, timed_out, folder)
    if failure:
        rec = _failed_record(task, failure, wall)
    else:
        summary = json.loads((folder / "summary.json").read_text())
        rec = _record(task, summary)
        if task.get("legs"):
            rec["legs"] = leg_fractions(folder / "run.lcmlog", summary["iterations"])
    write_json_atomic(folder / "timing.json", {"wall_s": round(wall, 3), "host": socket.gethostname(),
                                               "sim_host": sim_host_version(), "reference": reference})
    write_json_atomic(folder / "trial.json", rec)
    if not task.get("keep_logs", True):
        (folder / "run.lcmlog").unlink(missing_ok=True)
    return rec


FALL_KEYS = ("stop_on_fall", "authors_fall_count", "authors_fell", "tilt_fell_at_s", "upside_down_s",
             "upside_down_episodes")
def _run_limited(cmd: list[str], limit_s: float) -> tuple[int, str, bool]:
    """sim_host in a process group of its own, so that a trial past its
    limit is killed with everything it started; (exit, stderr, timed out)."""
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            errors="replace", preexec_fn=_die_with_parent, start_new_session=True)
    timed_out, deadline = False, time.monotonic() + limit_s
    try:
        while True:
            try:
                _, stderr = proc.communicate(timeout=min(POLL_S, max(0.0, deadline - time.monotonic())))
                break
            except subprocess.TimeoutExpired:
                if _cancelled():
                    raise TrialInterrupted("the sweep stopped: its sim_host was killed") from None
                if time.monotonic() >= deadline:
                    timed_out = True
                    _kill_group(proc.pid)
                    _, stderr = proc.communicate()
                    break
    finally:
        if proc.poll() is None:  # this worker or its sweep is being stopped: take sim_host along
            _kill_group(proc.pid)
            proc.wait()
        _kill_group(proc.pid)  # anything sim_host left behind in its group
    return proc.returncode, stderr, timed_out


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _tail(text: str) -> str:
    text = text.strip()
    return text if len(text) <= STDERR_TAIL else "..." + text[-STDERR_TAIL:]


def _failure(task: dict, cmd: list[str], rc: int, stderr: str, timed_out: bool, folder: Path) -> dict | None:
    """None for a trial that ran to its end (or ended early as a trial may);
    the failure for a crashed or timed-out one; raises for an interruption
    (no record) and for an error (a refused input ends the sweep)."""
    said = _last_error(stderr)  # sim_host's own word: the FMU and the call, where it knows them
    base = {"exit": rc, "signal": None, "stderr_tail": _tail(stderr), "limit_s": task["limit_s"],
            "partial_log": (folder / "run.lcmlog.part").is_file(), "message": said}
    if timed_out:
        return {**base, "outcome": "timed_out",
                "reason": f"still running after its wall-time limit of {task['limit_s']:g} s; its process group was killed"}
    if rc == EXIT_FMU_HUNG:
        return {**base, "outcome": "timed_out", "reason": "an FMU call did not return within sim_host's --fmu-timeout"}
    if rc == EXIT_FMU_EXITED:
        return {**base, "outcome": "crashed", "reason": "the FMU ended sim_host (exit) during the run"}
    if rc == EXIT_FMU_SIGNAL:
        return {**base, "outcome": "crashed",
                "reason": "the FMU sent SIGINT or SIGTERM to sim_host's own process during the run"}
    if rc == 130 or -rc in STOPPED:
        # sim_host runs in a session of its own: a terminal's Ctrl-C does not
        # reach it, and a signal its FMU sends itself is exit 5; this one came
        # from outside (the sweep stopping, or someone's kill)
        raise TrialInterrupted(f"{task['id']}: sim_host was stopped by a signal from outside the trial")
    if rc < 0:
        name = signal.Signals(-rc).name if -rc in signal.Signals._value2member_map_ else f"signal {-rc}"
        return {**base, "outcome": "crashed", "signal": name, "reason": f"sim_host was killed by {name}"}
    if rc in ENDED and (folder / "summary.json").is_file():
        return None
    if rc in ENDED or (rc == 1 and not said):
        # sim_host itself always says why it stops (a refused input: exit 1
        # and an error line); only code that ends the process on the spot
        # (_exit inside an FMU call) leaves no word and no summary
        return {**base, "outcome": "crashed",
                "reason": f"sim_host ended (exit {rc}) without a word and without writing summary.json: the "
                          f"FMU {_fmu_of(task)} ended the process (_exit or the like) inside one of its calls, "
                          f"{_last_logged(folder)} (fix: correct the FMU: it must return fmi2Error rather than "
                          "exit)"}
    raise TrialError(f"{task['id']}: sim_host exit {rc}: {' '.join(cmd)}\n{stderr.strip()}")


def _last_error(stderr: str) -> str:
    """sim_host's last error line without its prefix, or ''."""
    lines = [x for x in stderr.splitlines() if x.startswith("sim_host: error: ")]
    return lines[-1][len("sim_host: error: "):] if lines else ""


def _fmu_of(task: dict) -> str:
    """The FMU the trial's experiment names, as the repository names it."""
    try:
        import yaml
        exp = ROOT / task["experiment_file"]
        fmu = yaml.safe_load(exp.read_text()).get("fmu", "?")
        return os.path.relpath(os.path.normpath(exp.parent / fmu), ROOT)
    except (OSError, ValueError, AttributeError, TypeError):
        return "(unknown)"


def _last_logged(folder: Path) -> str:
    """Where the run was, from the log it left (its last full iteration)."""
    part = folder / "run.lcmlog.part"
    try:
        lcm_log = _lcm_log_module()
        last = None
        for _, _, m in lcm_log.events(part, {"REWARD"}, on_cut=lambda what: None):
            last = m
        if last is not None:
            return f"after iteration {last.iteration} (t = {last.sim_utime / 1e6:g} s, the last its log records)"
    except Exception:  # a cut log: say what is known
        pass
    return "in its first iteration (the log records none)" if part.is_file() else "before its log was open"


def _failed_record(task: dict, failure: dict, wall: float) -> dict:
    return {
        "id": task["id"], "sweep": task["sweep"], "condition": task["condition"],
        "robot": task["robot"], "trial": task["trial"], "seed": task["seed"],
        "quick": task["quick"], "spec_hash": task["spec_hash"],
        "outcome": failure.pop("outcome"), "iterations": 0, "period_s": task["period_s"],
        "failed_modules": 0, "velocity_mps": [], "failure": failure,
    }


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
