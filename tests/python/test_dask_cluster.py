"""The Dask path as a cluster of machines uses it: a `dask scheduler` and two
`dask worker` processes started from the command line on 127.0.0.1, a QUICK
sweep sent to them with SCHEDULER=tcp://127.0.0.1:PORT, both workers running
trials, and the trials byte-identical to the same sweep run locally."""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DASK = Path(sys.executable).parent / "dask"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def sweep(args, results: Path, scheduler: str | None = None) -> str:
    env = dict(os.environ, RESULTS=str(results), PYTHONPATH=str(ROOT / "tools"))
    env.pop("SCHEDULER", None)
    if scheduler:
        env["SCHEDULER"] = scheduler
    p = subprocess.run([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def trial_files(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.glob("trials/*/*/*/trial.json"))}


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers, separate processes as on
    separate machines; the workers see the repository at the same path."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    logs = [open(tmp_path / f"{n}.log", "w") for n in ("scheduler", "worker-a", "worker-b")]
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], cwd=ROOT, env=env, stdout=logs[0], stderr=subprocess.STDOUT)]
    try:
        for name, log in zip(("worker-a", "worker-b"), logs[1:]):
            procs.append(subprocess.Popen([str(DASK), "worker", address, "--name", name, "--nthreads", "1",
                                           "--nworkers", "1", "--host", "127.0.0.1", "--no-dashboard"],
                                          cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT))
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        for log in logs:
            log.close()


def test_two_dask_worker_processes_share_a_quick_sweep(cluster, tmp_path):
    from dask.distributed import Client
    with Client(cluster, timeout="60s") as client:
        client.wait_for_workers(2, timeout=120)
        client.get_task_stream()  # installs the scheduler's task-stream record
        t0 = time.time()
        out = sweep(["run", "fig3", "--quick"], tmp_path / "cluster", scheduler=cluster)
        stream = [t for t in client.get_task_stream(start=t0) if "run_trial" in t["key"]]
        names = {a: w["name"] for a, w in client.scheduler_info()["workers"].items()}
    assert "4 to run" in out, out
    ran_on = {}
    for t in stream:
        ran_on.setdefault(names.get(t["worker"], t["worker"]), set()).add(t["key"])
    assert len(stream) == 4 and sorted(ran_on) == ["worker-a", "worker-b"], ran_on
    local = tmp_path / "local"
    sweep(["run", "fig3", "--quick", "--workers", "1"], local)
    there = trial_files(tmp_path / "cluster" / "fig3-quick")
    assert len(there) == 4 and there == trial_files(local / "fig3-quick")
    for rec in there.values():
        assert json.loads(rec)["outcome"] == "completed"
    # each worker measured the speed reference for the trials it ran, the
    # driver once for the session
    for p in (tmp_path / "cluster" / "fig3-quick").glob("trials/*/*/*/timing.json"):
        ref = json.loads(p.read_text())["reference"]
        assert ref["us_per_step"] > 0 and ref["profile"] == "ussr-legacy", ref
    sessions = json.loads((tmp_path / "cluster" / "fig3-quick" / "sessions.json").read_text())
    assert len(sessions) == 1 and sessions[0]["reference"]["us_per_step"] > 0
