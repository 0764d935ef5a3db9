"""Faults during a run, through the real sim_host: failing FMU instances
(fmi2Error, fmi2Discard, NaN outputs), SIGINT/SIGTERM, and a full disk
while the log is written.  The run ends or goes on as
sim_host/cosim/README.md ("Faults during a run") says, and nothing already
written is lost, corrupted, or passed off as complete."""
from __future__ import annotations

import json
import resource
import signal
import subprocess
import time

import pytest

from helpers import ROOT, SIM_HOST, experiment, sim_host
import lcm_log
FAULT_FMU = ROOT / "build" / "test-fmus" / "fault_injector.fmu"


@pytest.mark.parametrize("kind,detail", [
    (0, "fmi2DoStep returned fmi2Error: fmi2DoStep: at t = 10: injected failure of module 3"),
    (1, "fmi2DoStep returned fmi2Discard: fmi2DoStep: at t = 10: injected discard of module 3"),
    (2, "non-finite actuator command"),
    (3, "non-finite learner state"),
])
def test_a_failing_instance_is_a_failed_module_and_the_run_goes_on(tmp_path, kind, detail):
    exp = experiment(tmp_path, fmu=FAULT_FMU, iterations=4,
                     controller=f"{{fail_module: 3, fail_at: 10, fail_kind: {kind}}}")
    out = tmp_path / "run"
    r = sim_host("--experiment", exp, "--out", out)
    assert "completed after 4 iterations" in r.stdout and "1 failed modules" in r.stdout
    failures = [e for e in lcm_log.table(out / "run.lcmlog", "EVENT") if e["kind_name"] == "FMU_FAILURE"]
    assert [(e["module"], e["detail"]) for e in failures] == [(3, detail)]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "completed" and summary["failed_modules"] == 1


def start_long_run(tmp_path, **popen):
    exp = experiment(tmp_path, iterations=100000)
    out = tmp_path / "run"
    p = subprocess.Popen([str(SIM_HOST), "--experiment", str(exp), "--out", str(out), "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen)
    return p, out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_flushes_the_log_and_marks_the_run_interrupted(tmp_path, sig):
    p, out = start_long_run(tmp_path)
    part = out / "run.lcmlog.part"
    deadline = time.monotonic() + 60
    while not (part.is_file() and part.stat().st_size > 200_000) and time.monotonic() < deadline:
        time.sleep(0.05)
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, stderr
    assert "interrupted; the log so far is" in stderr
    assert not (out / "run.lcmlog").exists() and not (out / "summary.json").exists()
    # Every event of the flushed log decodes and matches its checksum, the
    # log is closed by its last CHECKSUM, and the last event before says why
    # it ended (one in 64 runs a block's CHECKSUM comes between: the END
    # event was the block's 64th).
    events = list(lcm_log.events(part))
    assert events[0][1] == "RUN_INFO" and events[-1][1] == "CHECKSUM" and events[-1][2].last
    events = [e for e in events if e[1] != "CHECKSUM"]
    last = events[-1][2]
    assert events[-1][1] == "EVENT" and lcm_log.EVENT_KINDS[last.kind] == "END"
    assert last.detail == "interrupted"


def limit_file_size(limit: int):
    def preexec():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return preexec


def test_a_full_disk_stops_the_run_with_an_error_and_keeps_what_was_written(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    keep = out / "notes.txt"  # something already there, not the run's
    keep.write_text("field notes\n")
    exp = experiment(tmp_path, iterations=100000)
    t0 = time.monotonic()
    limit = 300_000  # bytes a file may grow to: the log hits it after a few iterations
    r = subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=120, preexec_fn=limit_file_size(limit))
    assert r.returncode == 1, r.stderr
    assert r.stderr.strip() == (f"sim_host: error: {out}/run.lcmlog: the LCM bus failed to carry or "
                                "log a message (disk full?); the run stops, and the events logged so "
                                f"far are in {out}/run.lcmlog.part")
    assert time.monotonic() - t0 < 60, "the run must stop at the first failed write"
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "run.lcmlog.part"]
    assert keep.read_text() == "field notes\n"
    # What was written is the run's start, up to the limit (the last event may be cut).
    part = (out / "run.lcmlog.part").read_bytes()
    assert 0 < len(part) <= limit
    assert next(lcm_log.events(out / "run.lcmlog.part"))[1] == "RUN_INFO"
