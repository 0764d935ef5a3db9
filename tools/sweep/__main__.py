"""Command line: python -m sweep (a package of the venv, pyproject.toml), see `--help`.

    run fig3 [fig4 ...] [--quick]   run what is missing, then results, figures, report
    report [--quick]                results, figures and report from the trials on disk
    bench                           sweep throughput with 1 and 2 workers
    snapshot SOURCE                 keep today's numbers as results/previous.json
    gait fig5 fig6 --logs DIR       the gaits learned in trial 0, from logs of their reruns
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
from pathlib import Path

from . import lock, runner
from . import spec as sp
from .trial import TrialError, reference_record, write_json_atomic


def finish(sweep: sp.Sweep, groups: list, root: Path) -> dict:
    from . import analysis, experiments, plots  # matplotlib: only once trials are to be analysed
    res = analysis.results(sweep, groups, runner.module_names)
    folder = sp.inside(root, root / sweep.tag)
    write_json_atomic(folder / "results.json", res)
    plots.write(res, experiments.ALL[sweep.analysis].FIGURES, folder)
    return res


class Sessions:
    """This session's entry in each sweep's sessions.json: written when its
    first trial finishes, rewritten after every later one and when the
    session ends (state finished, interrupted or error), so a session that
    is killed outright (kill -9, a lost machine) stays on record with its
    trials and time so far, as state "running"."""

    def __init__(self, sweeps, root: Path, before: dict, workers, reference: dict):
        self.sweeps, self.root, self.before, self.reference = sweeps, root, before, reference
        self.workers = workers or "all cores"
        self.t0 = time.monotonic()
        self.started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        self.id = f"{self.started}/{os.getpid()}"

    def update(self, groups, state: str = "running") -> None:
        for s in self.sweeps:
            n_new = sum(len(g.records) for g in groups if g.sweep is s) - self.before[s.tag]
            if n_new:
                self._write(self.root / s.tag, n_new, state)

    def _write(self, folder: Path, n_new: int, state: str) -> None:
        path = sp.inside(self.root, folder / "sessions.json")
        sessions = [e for e in (json.loads(path.read_text()) if path.is_file() else [])
                    if e.get("id") != self.id]
        sessions.append({"id": self.id, "state": state,
                         "elapsed_s": round(time.monotonic() - self.t0, 1), "workers": self.workers,
                         "new_trials": n_new, "sweeps_run_together": [x.tag for x in self.sweeps],
                         "reference": self.reference, "started_utc": self.started})
        text = json.dumps(sessions, indent=1, sort_keys=True) + "\n"
        spare = folder / SPARE
        try:
            write_json_atomic(path, sessions)
        except OSError:
            # A full disk: the room kept for this moment takes the last word
            # (state error), so the session does not stay "running".
            if not (spare.is_file() and len(text.encode()) <= spare.stat().st_size):
                raise
            with open(spare, "r+b") as f:
                f.write(text.encode())
                f.truncate()
            os.replace(spare, path)
            return
        if state == "running":
            _reserve(spare, 2 * len(text.encode()) + 4096)
        else:
            spare.unlink(missing_ok=True)


SPARE = ".sessions.json.spare"


def _reserve(path: Path, size: int) -> None:
    """Disk room for the session's last sessions.json (allocated, so a full
    disk can still take it)."""
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            if os.fstat(fd).st_size < size:
                os.posix_fallocate(fd, 0, size)
        finally:
            os.close(fd)
    except OSError:
        pass  # no room for it: the disk is already full


def cmd_run(args) -> int:
    root = sp.results_root()
    sweeps = [sp.load(n, args.quick) for n in args.sweeps]
    for line in (x for s in sweeps for x in sp.mixed_profiles(s, root)):
        print(f"sweep: note: {line}", file=sys.stderr)
    if args.dry_run:
        return dry_run(args, root, sweeps)
    stop_signal = runner.StopSignal()  # SIGTERM and SIGHUP end a sweep as Ctrl-C does, saying so
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, stop_signal)
    try:
        with lock.held([sp.inside(root, root / s.tag) for s in sweeps]):
            code = _run_locked(args, root, sweeps, stop_signal)
    except KeyboardInterrupt as exc:  # Ctrl-C before or after the trials ran, or a stop told by the run
        stop = exc if isinstance(exc, runner.Stopped) else runner.Stopped()
        if not stop.told:
            print(f"sweep: {stop.why} before any trial ran or after all had finished; nothing is lost",
                  flush=True)
        return stop.code
    late = stop_signal.stopped()  # arrived once every trial had finished: the results were written
    if late:
        print(f"sweep: {late.why} after all trials had finished; nothing is lost", flush=True)
        return late.code
    return code


def dry_run(args, root: Path, sweeps: list) -> int:
    """What `run` would do, without running or locking anything: per sweep,
    the trials whose records count (the current spec hash) and those it
    would start first."""
    for s in sweeps:
        groups = runner.groups_of(s, root, True, args.rerun_failed)
        done = sum(len(g.records) for g in groups)
        start = sum(len(g.next_trials()) for g in groups)
        state = "nothing to run" if not start else f"would start {start} trial(s)"
        print(f"{s.tag}: {done} trials done, {state} (dry run: nothing ran)")
    return 0


def _run_locked(args, root: Path, sweeps: list, stop: runner.StopSignal) -> int:
    # As the run counts them: with --rerun-failed, failed trials are not done.
    before = {s.tag: sum(len(g.records) for g in runner.groups_of(s, root, True, args.rerun_failed))
              for s in sweeps}
    reference = reference_record()  # the speed at the session's start; each trial records its own
    log = Sessions(sweeps, root, before, args.workers, reference)
    try:
        groups = runner.run(sweeps, root, args.workers, not args.no_logs, rerun_failed=args.rerun_failed,
                            trial_timeout=args.trial_timeout, on_trial=log.update, stop=stop)
    except runner.Stopped:  # finished trials are on disk: count them, write no results
        log.update([g for s in sweeps for g in runner.groups_of(s, root, True)], "interrupted")
        raise
    except (TrialError, OSError):  # the sweep ends: the trials it finished still get their session
        log.update([g for s in sweeps for g in runner.groups_of(s, root, True, args.rerun_failed)],
                   "error")
        raise
    log.update(groups, "finished")
    from . import report
    for s in sweeps:
        res = finish(s, [g for g in groups if g.sweep is s], root)
        state = "complete" if res["complete"] else "PARTIAL"
        n_failed = sum(len(g["failed_trials"]) for g in res["groups"])
        failed = f" ({n_failed} failed)" if n_failed else ""
        print(f"{s.tag}: {state}, {res['trials_done']} trials{failed} -> {root / s.tag}/results.json")
    print(f"report: {report.write(root, args.quick)}")
    return 0


def cmd_report(args) -> int:
    from . import experiments, report
    root = sp.results_root()
    for name in experiments.SWEEPS:
        s = sp.load(name, args.quick)
        groups = runner.groups_of(s, root, True)
        if any(g.records for g in groups):
            finish(s, groups, root)
    print(f"report: {report.write(root, args.quick)}")
    return 0


def cmd_gait(args) -> int:
    from . import gait
    for name in args.sweeps:
        for path in gait.rerun(name, sp.results_root(), args.logs, args.robot):
            print(f"gait: {path}")
    return 0


def cmd_snapshot(args) -> int:
    from .compare import snapshot
    print(f"snapshot: {snapshot(sp.results_root(), args.source)}")
    return 0
def seconds(text: str) -> float:
    """argparse type of --trial-timeout: seconds > 0."""
    try:
        x = float(text)
    except ValueError:
        x = 0.0
    if not 0 < x < float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds > 0 (fix: e.g. 600)")
    return x


def whole_number(text: str) -> int:
    """argparse type of --workers and --trials: a whole number >= 1."""
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number >= 1 (fix: e.g. 2)")
    return n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="sweep", description="the paper's experiments as resumable Dask sweeps")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run what is missing of the named sweeps")
    r.add_argument("sweeps", nargs="+", help="fig3, fig4, fig5, fig6, cpg, links or a sweep file")
    r.add_argument("--quick", action="store_true", help="QUICK: reduced trials and durations")
    r.add_argument("--workers", type=whole_number, help="LocalCluster workers (default: all cores)")
    r.add_argument("--no-logs", action="store_true", help="delete each run.lcmlog after its analysis")
    r.add_argument("--rerun-failed", action="store_true",
                   help="run the trials recorded as crashed or timed_out again")
    r.add_argument("--dry-run", action="store_true",
                   help="only say how many trials are done and how many would start; run nothing")
    r.add_argument("--trial-timeout", type=seconds, metavar="S",
                   help="wall-time limit of every trial (default: from its expected cost, runner.wall_limit)")
    p = sub.add_parser("report", help="results, figures and report from the trials on disk")
    p.add_argument("--quick", action="store_true")
    b = sub.add_parser("bench", help="sweep throughput with 1 and 2 workers")
    b.add_argument("--trials", type=whole_number, default=8)
    g = sub.add_parser("gait", help="rerun trial 0 of each robot's learning condition with its log and keep "
                       "the gait it learned (gait.py)")
    g.add_argument("sweeps", nargs="+", help="fig5, fig6")
    g.add_argument("--logs", type=Path, required=True, help="folder for the reruns' logs (outside the results)")
    g.add_argument("--robot", action="append", help="only this robot (file stem); repeatable")
    n = sub.add_parser("snapshot", help="keep today's numbers as results/previous.json, for the "
                       "report after a rerun")
    n.add_argument("source", help="what they are, e.g. 'results at commit 721fb90'")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "bench":
            from .bench import main as bench_main
            return bench_main(args.trials)
        return {"run": cmd_run, "report": cmd_report, "snapshot": cmd_snapshot, "gait": cmd_gait}[args.cmd](args)
    except (sp.SpecError, TrialError) as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:  # a full disk while results, figures or the report are written
        print(f"sweep: cannot write {exc.filename or 'the results'}: {exc.strerror or exc} (fix: free "
              "disk space, then `python -m sweep report` rebuilds them from the trials on disk)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
