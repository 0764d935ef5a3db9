"""A sweep whose trials crash, hang or end the process (issue 16): through
the real sweep tool on a real local Dask cluster, with the fault-injection
FMU (tests/fmus/fault_injector) in one trial each.  The sweep finishes,
records those trials as failed (crashed, timed_out) with the reason, keeps
their partial logs, leaves no process behind, reruns them only when asked,
and the other trials are byte for byte those of a sweep without them."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

from helpers import FAULT_ROBOT, ROOT, interrupt_a_hanging_sweep, sim_hosts_under, sweep_file

MANIFEST = tomllib.loads((ROOT / "tests" / "bad_inputs" / "manifest.toml").read_text())
FAULTS = [c for c in MANIFEST["fmu_fault"] if "sweep" in c]
TIMEOUT = 5  # --trial-timeout: the hanging trial's wall-time limit, s (the others take under 1 s)


def sweep(args, results: Path) -> str:
    env = dict(os.environ, RESULTS=str(results))
    p = subprocess.run([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "Traceback" not in p.stdout + p.stderr
    return p.stdout


def learning_files(results: Path) -> dict:
    folder = results / "faults-quick" / "trials" / "learning"
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.glob("*/*/trial.json"))}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("faults")
    faulty, clean = tmp / "faulty", tmp / "clean"
    spec = sweep_file(tmp, FAULTS)
    out = sweep(["run", str(spec), "--quick", "--workers", "2", "--trial-timeout", str(TIMEOUT)], faulty)
    (tmp / "clean-spec").mkdir()
    sweep(["run", str(sweep_file(tmp / "clean-spec", [])), "--quick", "--workers", "2"], clean)
    return faulty, clean, out, spec


def test_failed_trials_are_recorded_with_their_reason(runs):
    faulty, _, out, _ = runs
    assert len(FAULTS) == 3
    assert f"{len(FAULTS)} failed trials (kept as failed; `--rerun-failed` runs them again):" in out
    for c in FAULTS:
        folder = faulty / "faults-quick" / "trials" / c["name"] / "atron-crawler" / "00"
        rec = json.loads((folder / "trial.json").read_text())
        reason = c["sweep"]["reason"].format(trial_timeout=TIMEOUT)
        assert rec["outcome"] == c["sweep"]["outcome"], rec
        assert rec["failure"]["reason"] == reason
        assert f"faults-quick/{c['name']}/atron-crawler/00: {c['sweep']['outcome']}: {reason}" in out
        assert rec["velocity_mps"] == [] and rec["failure"]["partial_log"]
        assert (folder / "run.lcmlog.part").stat().st_size > 0
        assert not (folder / "summary.json").exists()
        if c["sweep"]["outcome"] == "crashed" and c.get("fail_kind") != 7:
            assert "the FMU crashed (SIGSEGV) during fmi2DoStep of module x4 (3)" in rec["failure"]["stderr_tail"]
    res = json.loads((faulty / "faults-quick" / "results.json").read_text())
    failed = {g["condition"]: g["failed_trials"] for g in res["groups"]}
    assert failed["learning"] == [] and all(len(failed[c["name"]]) == 1 for c in FAULTS)
    assert res["complete"]


def test_no_process_of_a_failed_trial_is_left(runs):
    faulty, _, _, _ = runs
    assert sim_hosts_under(faulty) == []


def test_the_other_trials_equal_a_clean_run(runs):
    faulty, clean, _, _ = runs
    a, b = learning_files(faulty), learning_files(clean)
    assert len(a) == 2 and a == b
    ra = json.loads((faulty / "faults-quick" / "results.json").read_text())
    rb = json.loads((clean / "faults-quick" / "results.json").read_text())
    assert [g for g in ra["groups"] if g["condition"] == "learning"] == rb["groups"]


def test_failed_trials_run_again_only_when_asked(runs):
    faulty, _, _, spec = runs
    before = learning_files(faulty)
    out = sweep(["run", str(spec), "--quick", "--workers", "2"], faulty)
    assert "faults-quick: all 5 trials already done" in out and "3 failed trials" in out
    out = sweep(["run", str(spec), "--quick", "--workers", "2", "--rerun-failed", "--trial-timeout",
                 str(TIMEOUT)], faulty)
    assert "faults-quick: 2 trials already done, 3 to run" in out and "3 failed trials" in out
    assert learning_files(faulty) == before


def test_ctrl_c_while_a_trial_hangs_leaves_no_process(tmp_path):
    """Ctrl-C reaches the sweep's process group; sim_host, in a group of its
    own, is stopped when its worker goes (SIGTERM) and honours it although
    its fmi2DoStep never returns."""
    hang = [c for c in FAULTS if c["sweep"]["outcome"] == "timed_out"]
    spec = sweep_file(tmp_path, hang)
    results = tmp_path / "results"
    part = results / "faults-quick" / "trials" / hang[0]["name"] / "atron-crawler" / "00" / "run.lcmlog.part"
    interrupt_a_hanging_sweep(["run", str(spec), "--quick", "--workers", "2"], results, part,
                              dict(os.environ, RESULTS=str(results)), start_s=120, leave_s=10)
    assert not (part.parent / "trial.json").exists()  # interrupted, not failed: it runs again


def test_a_killed_sweep_keeps_its_session_on_record(tmp_path):
    """kill -9 of the whole sweep (no handler runs): sessions.json still has
    the session, as state running, with the trial it finished; the rerun
    adds its own, finished, and the report's line says one was killed."""
    spec = sweep_file(tmp_path, [])
    results = tmp_path / "results"
    sessions = results / "faults-quick" / "sessions.json"
    env = dict(os.environ, RESULTS=str(results))
    p = subprocess.Popen([sys.executable, "-m", "sweep", "run", str(spec), "--quick", "--workers", "1"],
                         cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True)
    deadline = time.monotonic() + 300
    while not sessions.is_file():
        assert p.poll() is None and time.monotonic() < deadline, p.stdout.read() if p.poll() is not None else ""
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=60)
    (killed,) = json.loads(sessions.read_text())
    assert killed["state"] == "running" and killed["new_trials"] == 1 and killed["elapsed_s"] > 0
    out = sweep(["run", str(spec), "--quick", "--workers", "1"], results)
    assert "faults-quick: 1 trials already done, 1 to run" in out
    first, second = json.loads(sessions.read_text())
    assert first == killed and second["state"] == "finished" and second["new_trials"] == 1
    from sweep import report  # the per-sweep line of results/REPORT.md
    assert "1 of them ended without closing their record (killed)" in report._killed([first, second])
    assert report._killed([second]) == ""


# ---- issue 31: signals and exits inside a trial, the user's signals, the
# results folder's lock, a full disk, Dask's scratch files ----------------

# fail_kind of the fault-injection FMU -> what the trial's record must say
IN_TRIAL = {
    "exit1": (8, "sim_host ended (exit 1) without a word and without writing summary.json: the FMU "
                 "build/test-fmus/fault_injector.fmu ended the process (_exit or the like) inside one of its calls, "
                 "after iteration 0 (t = 7 s, the last its log records)"),
    "exit0": (9, "sim_host ended (exit 0) without a word and without writing summary.json: the FMU "
                 "build/test-fmus/fault_injector.fmu ended the process (_exit or the like) inside one of its calls, "
                 "after iteration 0 (t = 7 s, the last its log records)"),
    "overflow": (10, "sim_host was killed by SIGSEGV"),
    "sigterm": (11, "the FMU sent SIGINT or SIGTERM to sim_host's own process during the run"),
    "sigint": (12, "the FMU sent SIGINT or SIGTERM to sim_host's own process during the run"),
}
SAID = {
    "overflow": "the FMU crashed (SIGSEGV, a stack overflow) during fmi2DoStep of module x4 (3)",
    "sigterm": "the FMU sent SIGTERM to the host's own process during fmi2DoStep of module x4 (3)",
    "sigint": "the FMU sent SIGINT to the host's own process during fmi2DoStep of module x4 (3)",
}


def started(args, results: Path, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "sweep", *args], cwd=ROOT,
                            env=dict(os.environ, RESULTS=str(results), **kw), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)


def wait_for(cond, p: subprocess.Popen, timeout: float = 300) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        assert p.poll() is None and time.monotonic() < deadline, p.stdout.read() if p.poll() is not None else ""
        time.sleep(0.05)


def records(results: Path) -> list[Path]:
    return sorted(results.glob("*/trials/*/*/*/trial.json"))


def test_a_signal_or_exit_inside_a_trial_is_a_crash_that_names_the_fmu(tmp_path):
    """An FMU that signals its own process, calls _exit(0 or 1) or overflows
    its stack: the trial is crashed (not interrupted: the rerun does not end
    at it), and the record names the FMU and the call or the iteration."""
    faults = [{"name": n, "fail_kind": k} for n, (k, _) in IN_TRIAL.items()]
    spec = sweep_file(tmp_path, faults)
    results = tmp_path / "results"
    for args in ([], ["--rerun-failed"]):
        out = sweep(["run", str(spec), "--quick", "--workers", "2", *args], results)
        assert f"{len(faults)} failed trials" in out, out
        for name, (_, reason) in IN_TRIAL.items():
            rec = json.loads((results / "faults-quick" / "trials" / name / "atron-crawler" / "00" /
                              "trial.json").read_text())
            assert rec["outcome"] == "crashed" and rec["failure"]["reason"].startswith(reason), rec["failure"]
            if name in SAID:
                assert SAID[name] in rec["failure"]["message"] and SAID[name] in out


def test_ctrl_c_counts_the_trials_on_disk_and_leaves_no_dask_files(tmp_path):
    """The count said after Ctrl-C is the count of records on disk once the
    workers are gone; Dask's scratch and lock files go with the cluster."""
    spec = tmp_path / "many.yaml"
    spec.write_text("name: many\nanalysis: fig5\nconditions:\n  - {label: learning, experiment: "
                    f"tools/experiments/crawler-learning.yaml, robots: [{FAULT_ROBOT}], trials: 12}}\n"
                    "quick: {iterations: 3}\n")
    results, scratch = tmp_path / "results", tmp_path / "tmpdir"
    scratch.mkdir()
    p = started(["run", str(spec), "--quick", "--workers", "2"], results, TMPDIR=str(scratch))
    wait_for(lambda: len(records(results)) >= 2, p)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 130 and "Traceback" not in out, out
    n = len(records(results))
    assert f"many-quick: interrupted; {n} finished trials are kept, rerun to go on" in out, (n, out)
    assert list(scratch.iterdir()) == []
    (session,) = json.loads((results / "many-quick" / "sessions.json").read_text())
    assert session["state"] == "interrupted" and session["new_trials"] == n


def test_sigterm_to_a_sweep_says_what_happened(tmp_path):
    spec = sweep_file(tmp_path, [])
    results = tmp_path / "results"
    p = started(["run", str(spec), "--quick", "--workers", "1"], results)
    wait_for(lambda: len(records(results)) >= 1, p)
    p.send_signal(signal.SIGTERM)  # the sweep alone, as a process manager does
    out, _ = p.communicate(timeout=120)
    n = len(records(results))
    assert p.returncode == 143 and f"faults-quick: stopped by SIGTERM; {n} finished trials are kept" in out, out
    assert "Traceback" not in out


def test_a_hanging_fmu_that_ignores_signals_does_not_outlive_its_sweep(tmp_path):
    spec = sweep_file(tmp_path, [{"name": "deaf", "fail_kind": 13}])
    results = tmp_path / "results"
    part = results / "faults-quick" / "trials" / "deaf" / "atron-crawler" / "00" / "run.lcmlog.part"
    p = started(["run", str(spec), "--quick", "--workers", "2"], results)
    wait_for(lambda: part.is_file() and part.stat().st_size > 0, p)
    time.sleep(2)  # inside the hanging call by now (it starts at t = 10 s of 21)
    assert sim_hosts_under(results)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 130, out
    deadline = time.monotonic() + 5
    while sim_hosts_under(results) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert sim_hosts_under(results) == []


def test_a_second_sweep_on_the_same_folder_waits_and_says_who_holds_it(tmp_path):
    spec = sweep_file(tmp_path, [])
    results = tmp_path / "results"
    first = started(["run", str(spec), "--quick", "--workers", "1"], results)
    wait_for(lambda: (results / "faults-quick" / ".sweep.lock").is_file(), first)
    time.sleep(1)
    second = started(["run", str(spec), "--quick", "--workers", "1"], results)
    out1, _ = first.communicate(timeout=300)
    out2, _ = second.communicate(timeout=300)
    assert first.returncode == 0 and second.returncode == 0, out1 + out2
    assert f"is in use by sweep pid {first.pid} on " in out2, out2
    assert "faults-quick: all 2 trials already done" in out2, out2
    sessions = json.loads((results / "faults-quick" / "sessions.json").read_text())
    assert [s["new_trials"] for s in sessions] == [2], sessions


def test_a_session_ended_by_a_full_disk_is_not_left_running(tmp_path):
    """RESULTS on a 180 kB file system: the first trial (a 107 kB log) fits,
    the second does not; the session's record ends as error."""
    results = tmp_path / "small"
    results.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=180k", "tmpfs", str(results)],
                      capture_output=True).returncode:
        pytest.skip("cannot mount a small tmpfs here (needs root)")
    try:
        spec = sweep_file(tmp_path, [])
        p = subprocess.run([sys.executable, "-m", "sweep", "run", str(spec), "--quick", "--workers", "1"],
                           cwd=ROOT, env=dict(os.environ, RESULTS=str(results)), capture_output=True, text=True,
                           timeout=300)
        assert p.returncode == 1 and "Traceback" not in p.stderr, p.stdout + p.stderr
        (session,) = json.loads((results / "faults-quick" / "sessions.json").read_text())
        assert session["state"] == "error" and session["new_trials"] == 1, session
    finally:
        subprocess.run(["umount", str(results)], check=True)
