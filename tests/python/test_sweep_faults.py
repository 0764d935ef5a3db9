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

ROOT = Path(__file__).resolve().parents[2]
MANIFEST = tomllib.loads((ROOT / "tests" / "bad_inputs" / "manifest.toml").read_text())
FAULTS = [c for c in MANIFEST["fmu_fault"] if "sweep" in c]
FAULT_FMU = ROOT / "build" / "test-fmus" / "fault_injector.fmu"
ROBOT = "robots/atron-crawler.yaml"
TIMEOUT = 10  # --trial-timeout: the hanging trial's wall-time limit, s


def sweep(args, results: Path) -> str:
    env = dict(os.environ, RESULTS=str(results))
    p = subprocess.run([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "Traceback" not in p.stdout + p.stderr
    return p.stdout


def sweep_file(tmp: Path, faults: list[dict]) -> Path:
    """Two learning trials of the crawler, and one trial per fault."""
    conds = [f"  - {{label: learning, experiment: tools/experiments/crawler-learning.yaml, robots: [{ROBOT}], trials: 2}}"]
    for c in faults:
        exp = tmp / f"{c['name']}.yaml"
        exp.write_text(f"name: {c['name']}\nrobot: {ROOT / ROBOT}\nfmu: {FAULT_FMU}\nperiod: 7.0\ncomm_step: 0.05\n"
                       f"iterations: 3\nposes_every: 0\n"
                       f"controller: {{fail_module: 3, fail_at: 10, fail_kind: {c['fail_kind']}}}\n")
        conds.append(f"  - {{label: {c['name']}, experiment: {exp}, robots: [{ROBOT}], trials: 1}}")
    path = tmp / "faults.yaml"
    path.write_text("name: faults\nanalysis: fig5\nconditions:\n" + "\n".join(conds) + "\nquick: {iterations: 3}\n")
    return path


def learning_files(results: Path) -> dict:
    folder = results / "faults-quick" / "trials" / "learning"
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.glob("*/*/trial.json"))}


def sim_hosts_under(folder: Path) -> list[str]:
    """Command lines of running sim_host processes that write under folder."""
    found = []
    for d in Path("/proc").iterdir():
        try:
            cmd = (d / "cmdline").read_bytes().split(b"\0")
        except (OSError, ValueError):
            continue
        if cmd and cmd[0].endswith(b"sim_host") and str(folder).encode() in b" ".join(cmd):
            found.append(b" ".join(cmd).decode())
    return found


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
        assert rec["outcome"] == c["sweep"]["outcome"], rec
        assert rec["failure"]["reason"] == c["sweep"]["reason"]
        assert f"faults-quick/{c['name']}/atron-crawler/00: {c['sweep']['outcome']}: {c['sweep']['reason']}" in out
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
    env = dict(os.environ, RESULTS=str(results))
    p = subprocess.Popen([sys.executable, "-m", "sweep", "run", str(spec), "--quick", "--workers", "2"], cwd=ROOT,
                         env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    part = results / "faults-quick" / "trials" / hang[0]["name"] / "atron-crawler" / "00" / "run.lcmlog.part"
    deadline = time.monotonic() + 120
    while not (part.is_file() and part.stat().st_size > 0):
        assert p.poll() is None and time.monotonic() < deadline, p.stdout.read() if p.poll() is not None else ""
        time.sleep(0.1)
    time.sleep(2)  # inside the hanging call by now (it starts at t = 10 s of 21)
    assert sim_hosts_under(results)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 130 and "interrupted;" in out and "Traceback" not in out, out
    deadline = time.monotonic() + 10
    while sim_hosts_under(results) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert sim_hosts_under(results) == []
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
