"""Running sweeps on Dask distributed, resumably.

Every trial is a task; its result lives in its own folder and counts only
when trial.json is there with the current spec hash, so a rerun after any
interruption runs exactly the missing trials.  By default the tasks run on a
LocalCluster with one single-threaded worker process per core; with
SCHEDULER=tcp://host:port they go to an existing cluster whose workers see
this repository at the same path.

A trial that crashes or runs past its wall-time limit is recorded as failed
(trial.py) and the sweep goes on; failed trials are listed at the end and in
results.json, and run again only with rerun_failed (`--rerun-failed`).
"""
from __future__ import annotations

import contextlib
import os
import signal
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import spec as sp
from .progress import Progress
from .trial import FAILED, POLL_S, TrialError, TrialInterrupted, read_record, run_trial

# A trial's wall-time limit, from its expected cost (module-steps): one
# module for one communication step costs 24-27 us of a trial on this
# machine (sim_host/cosim/README.md, "Cost of the co-simulation"); the
# factor covers a machine shared with other jobs, the floor start-up and
# settling.  A hung trial is thus stopped, a slow one never.
SECONDS_PER_MODULE_STEP = 30e-6
LIMIT_FACTOR = 20
LIMIT_FLOOR_S = 120.0


def wall_limit(cost: float) -> float:
    return round(LIMIT_FLOOR_S + LIMIT_FACTOR * SECONDS_PER_MODULE_STEP * cost, 1)


@dataclass
class Group:
    """The trials of one condition on one robot."""
    sweep: sp.Sweep
    cond: sp.Condition
    robot: str
    exp_file: Path
    spec: dict      # sp.resolved(exp_file, robot): what the spec hash covers
    records: dict = field(default_factory=dict)    # trial -> record
    running: set = field(default_factory=set)
    cost: float = 0.0
    trial_timeout: float | None = None    # overrides wall_limit(cost)

    @property
    def dynamic(self) -> bool:
        return self.cond.until_completed > 0

    def folder(self, root: Path, trial: int) -> Path:
        return sp.inside(root, root / self.sweep.tag / "trials" / self.cond.label / Path(self.robot).stem
                         / f"{trial:02d}")

    def task(self, root: Path, trial: int, keep_logs: bool) -> dict:
        name = self.cond.experiment_doc.get("name", Path(self.cond.experiment).stem)
        seed = sp.seed_of(name, self.robot, self.cond.first_seed_trial + trial)
        return {
            "id": f"{self.sweep.tag}/{self.cond.label}/{Path(self.robot).stem}/{trial:02d}",
            "sweep": self.sweep.tag, "condition": self.cond.label, "robot": self.robot,
            "trial": trial, "seed": seed, "quick": self.sweep.quick,
            # Relative to ROOT (sim_host's working directory): logs name it so.
            "experiment_file": os.path.relpath(self.exp_file, sp.ROOT), "folder": str(self.folder(root, trial)),
            "spec_hash": sp.spec_hash(self.spec, self.robot, seed),
            "legs": self.sweep.analysis == "fig4", "keep_logs": keep_logs,
            "poses_every": sp.poses_every(self.cond),
            "period_s": self.cond.experiment_doc["period"],
            "limit_s": self.trial_timeout or wall_limit(self.cost),
        }

    def failed(self) -> list[dict]:
        """The failed trials among those that make the result."""
        return [r for r in self.selected()[0] if r["outcome"] in FAILED]

    def selected(self) -> tuple[list[dict], bool]:
        """The records that make the result, in trial order, and whether the
        group is complete.  until_completed: the shortest prefix 0..n-1 that
        holds the wanted number of completed trials (independent of which
        trials happened to finish first)."""
        out, ok = [], 0
        limit = self.cond.max_trials if self.dynamic else self.cond.trials
        for t in range(limit):
            rec = self.records.get(t)
            if rec is None:
                return out, False
            out.append(rec)
            ok += rec["outcome"] == "completed"
            if self.dynamic and ok >= self.cond.until_completed:
                return out, True
        return out, True

    def next_trials(self) -> list[int]:
        """Trials to start now."""
        if not self.dynamic:
            return [t for t in range(self.cond.trials) if t not in self.records and t not in self.running]
        if self.selected()[1]:
            return []
        # Along 0, 1, ...: a missing trial (one interrupted while later ones
        # finished, say) runs before any fresh one, and a running or missing
        # trial is counted as if it will complete.
        expected, start = 0, []
        for t in range(self.cond.max_trials):
            if expected >= self.cond.until_completed:
                break
            rec = self.records.get(t)
            if rec is None and t not in self.running:
                start.append(t)
            expected += rec is None or rec["outcome"] == "completed"
        return start


def module_names(robot: str) -> list[str]:
    return sp.robot_modules(sp.ROOT / robot)


def groups_of(sweep: sp.Sweep, root: Path, keep_logs: bool, rerun_failed: bool = False,
              trial_timeout: float | None = None) -> list[Group]:
    """The sweep's groups with the records on disk; with rerun_failed, a
    failed trial's record is left out, so the trial runs again."""
    out = []
    for cond in sweep.conditions:
        exp_file = sp.experiment_file(sweep, cond, root)
        steps = cond.iterations * cond.experiment_doc["period"] / cond.experiment_doc["comm_step"]
        for robot in cond.robots:
            g = Group(sweep, cond, robot, exp_file, sp.resolved(exp_file, robot),
                      cost=steps * len(module_names(robot)), trial_timeout=trial_timeout)
            limit = cond.max_trials if g.dynamic else cond.trials
            for t in range(limit):
                task = g.task(root, t, keep_logs)
                rec = read_record(Path(task["folder"]), task["spec_hash"])
                if rec is not None and not (rerun_failed and rec["outcome"] in FAILED):
                    g.records[t] = rec
            out.append(g)
    return out


@contextlib.contextmanager
def local_cluster(n_workers: int):
    """n single-threaded worker processes on 127.0.0.1.  Ctrl-C in a
    terminal reaches every process of its group: the workers inherit SIGINT
    ignored (no KeyboardInterrupt tracebacks from each of them) and this
    process, which sees it, shuts them down.  Their scratch space (Dask's
    lock files) is a folder of this sweep's, removed with the cluster."""
    import dask
    from dask.distributed import LocalCluster
    with tempfile.TemporaryDirectory(prefix="sweep-dask-") as scratch, \
            dask.config.set({"temporary-directory": scratch}):
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address="127.0.0.1:0", silence_logs=50, local_directory=scratch)
        finally:
            signal.signal(signal.SIGINT, previous)
        try:
            yield cluster
        finally:
            cluster.close()


class Stopped(KeyboardInterrupt):
    """The sweep was stopped: Ctrl-C, or a signal (`why` says which; `code`
    is the exit status, 128 + the signal).  `told`: the user has been told
    how many trials are kept."""

    def __init__(self, why: str = "interrupted", code: int = 130):
        super().__init__(why)
        self.why, self.code, self.told = why, code, False


class StopSignal:
    """A handler of SIGTERM and SIGHUP, and of SIGINT while trials run, that
    only records the signal; the run loop acts on it within a second (check)
    and once more when the last trial has finished.  Raising in the handler
    itself could land in a finaliser of Dask's, where Python prints and
    drops the exception, and the sweep would run on."""

    def __init__(self):
        self.signum: int | None = None

    def __call__(self, signum, _frame):
        self.signum = self.signum or signum

    def stopped(self) -> Stopped | None:
        if not self.signum:
            return None
        if self.signum == signal.SIGINT:
            return Stopped()  # Ctrl-C: "interrupted", 130
        return Stopped(f"stopped by {signal.Signals(self.signum).name}", 128 + self.signum)

    def check(self) -> None:
        if self.signum:
            raise self.stopped()


def client_for(workers: int | None, stack: contextlib.ExitStack):
    """A Dask client, closed with `stack`: SCHEDULER's cluster, or a
    LocalCluster of one worker process per core (or `workers`)."""
    from dask.distributed import Client
    address = os.environ.get("SCHEDULER")
    if address:
        try:
            return stack.enter_context(Client(address, timeout="20s"))
        except (OSError, ValueError, TypeError) as exc:  # unreachable, or not an address
            raise sp.SpecError(f"SCHEDULER={address}: cannot reach a Dask scheduler there: {exc} (fix: set "
                               "SCHEDULER=tcp://HOST:PORT of a running `dask scheduler` whose `dask worker`s see "
                               "this repository at the same path, or unset it to run on this machine)") from None
    cluster = stack.enter_context(local_cluster(workers or os.cpu_count() or 1))
    return stack.enter_context(Client(cluster))


def _running(client, pending: int) -> int:
    """Trials being processed by a worker now (the rest of pending wait);
    a worker may hold more tasks than threads, so cap at its threads."""
    try:
        busy = sum(min(len(keys), client.nthreads()[w]) for w, keys in client.processing().items())
        return min(pending, busy)
    except Exception:  # the bar must not end a sweep
        return pending


def _wait_cancelled(futures, timeout_s: float = 5.0) -> None:
    """Until the cancelled trials have stopped (a trial asks every
    trial.POLL_S), so the trials counted on disk afterwards are all."""
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end and any(f.status == "pending" for f in futures):
        time.sleep(0.2)
    time.sleep(2 * POLL_S)


def report_failed(groups: list[Group]) -> None:
    """One line per failed trial that is part of the result."""
    failed = [r for g in groups for r in g.failed()]
    if not failed:
        return
    print(f"{len(failed)} failed trials (kept as failed; `--rerun-failed` runs them again):")
    for r in failed:
        said = r["failure"].get("message")  # sim_host's line naming the FMU and the call
        print(f"  {r['id']}: {r['outcome']}: {r['failure']['reason']}" + (f"\n    {said}" if said else ""))


def run(sweeps: list[sp.Sweep], root: Path, workers: int | None = None, keep_logs: bool = True,
        client=None, rerun_failed: bool = False, trial_timeout: float | None = None,
        on_trial=None, stop: StopSignal | None = None) -> list[Group]:
    """Runs what is missing of every sweep, low trial numbers first (in the
    order the sweeps are given), so a partial run covers every robot.  A
    given client is used and left open (the benchmark).  on_trial(groups)
    is called after every finished trial; a signal `stop` recorded ends the
    run as Ctrl-C does."""
    groups = [g for s in sweeps for g in groups_of(s, root, keep_logs, rerun_failed, trial_timeout)]
    todo = [(g, t) for g in groups for t in g.next_trials()]
    n_done = sum(len(g.records) for g in groups)
    label = "+".join(s.tag for s in sweeps)
    if not todo:
        print(f"{label}: all {n_done} trials already done")
        report_failed(groups)
        return groups
    print(f"{label}: {n_done} trials already done, {len(todo)} to run", flush=True)
    stack = contextlib.ExitStack()
    try:
        return _run(groups, todo, sweeps, root, keep_logs, label, n_done, on_trial,
                    client or client_for(workers, stack), stop or StopSignal())
    except Stopped as stop:
        stack.close()  # the cluster's workers are gone, or the trials cancelled: nothing more is written
        kept = sum(len(g.records) for s in sweeps for g in groups_of(s, root, keep_logs))
        print(f"{label}: {stop.why}; {kept} finished trials are kept, rerun to go on", flush=True)
        stop.told = True
        raise
    finally:
        stack.close()


def _run(groups, todo, sweeps, root, keep_logs, label, n_done, on_trial, client, stop) -> list[Group]:
    from dask.distributed import wait
    prog = Progress(label, sum(g.cost for g, _ in todo), len(todo), n_done)
    futures, order = {}, 0

    def submit(g: Group, t: int):
        nonlocal order
        order += 1
        g.running.add(t)
        f = client.submit(run_trial, g.task(root, t, keep_logs), pure=False, priority=-order)
        futures[f] = (g, t)

    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, stop) if main else None
    try:
        # trial-major order: a partial run has early trials of every sweep and robot
        for g, t in sorted(todo, key=lambda gt: (gt[1], sweeps.index(gt[0].sweep))):
            submit(g, t)
        while futures:
            stop.check()
            try:
                finished, _ = wait(list(futures), timeout=1.0, return_when="FIRST_COMPLETED")
            except TimeoutError:  # nothing finished this second: refresh the bar
                finished = []
            for f in finished:
                g, t = futures.pop(f)
                g.running.discard(t)
                g.records[t] = f.result()  # a TrialError ends the sweep
                prog.finished(g.cost)
                if on_trial:
                    on_trial(groups)
                for t2 in g.next_trials():
                    prog.grow(g.cost)
                    submit(g, t2)
            prog.show(_running(client, len(futures)))
        stop.check()  # a signal during the last trial's wait
        prog.show(0, force=True)
    except Stopped:
        prog.close()
        raise
    except KeyboardInterrupt:
        prog.close()
        raise Stopped() from None
    except TrialInterrupted as exc:  # a trial's sim_host was killed from outside
        prog.close()
        raise Stopped(f"interrupted ({exc})") from None
    except TrialError:
        prog.close()
        raise
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
        # Running trials see their task cancelled and kill their sim_host
        # (trial._cancelled), on this machine's workers or a cluster's.
        client.cancel(list(futures))
        if futures:
            _wait_cancelled(list(futures))
    prog.close()
    report_failed(groups)
    return groups
