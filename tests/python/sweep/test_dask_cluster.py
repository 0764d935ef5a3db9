"""The Dask path as a cluster of machines uses it: the README's three
commands ("A Dask cluster of your own") run as written, on a free port of
127.0.0.1 and with no extra environment (no PYTHONPATH: the sweep tool is a
package of the venv): a `dask scheduler`, two `dask worker` processes, and
`SCHEDULER=... make fig3 QUICK=1`; both workers run trials, and the trials
are byte-identical to the same sweep run locally."""
from __future__ import annotations

import json
import os
import re
import shlex
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import ROOT, interrupt_a_hanging_sweep, sweep_file

MARK = "<!-- dask-cluster:"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def readme_commands(port: int) -> list[str]:
    """The README's scheduler, worker and sweep lines, on `port`."""
    text = (ROOT / "README.md").read_text()
    block = re.search(re.escape(MARK) + r".*?\n```sh\n(.*?)```", text, re.S)
    assert block, f"README.md: no {MARK} block"
    lines = block.group(1).strip().splitlines()
    assert len(lines) == 3 and all("8786" in line for line in lines), lines
    return [line.replace("8786", str(port)) for line in lines]


def plain_env(**extra) -> dict:
    """This environment without what would make the commands pass by
    accident: no PYTHONPATH, no SCHEDULER, no outer make's job server."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "SCHEDULER", "MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    return {**env, **extra}


def sweep(args, results: Path) -> str:
    p = subprocess.run([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=plain_env(RESULTS=str(results)),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def trial_files(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.glob("trials/*/*/*/trial.json"))}


@pytest.fixture
def cluster(tmp_path):
    """The README's scheduler and two of its workers, separate processes as
    on separate machines; yields the address and the sweep's command."""
    port = free_port()
    scheduler, worker, run = readme_commands(port)
    logs = [open(tmp_path / f"{n}.log", "w") for n in ("scheduler", "worker-a", "worker-b")]
    procs = []
    try:
        for line, log in zip((scheduler, worker, worker), logs):
            procs.append(subprocess.Popen(shlex.split(line), cwd=ROOT, env=plain_env(), stdout=log,
                                          stderr=subprocess.STDOUT))
        yield f"tcp://127.0.0.1:{port}", run
    finally:
        # The workers before their scheduler: a worker whose scheduler went
        # first waits 8 s for its process before its nanny kills it.
        for group in (procs[1:], procs[:1]):
            for p in group:
                p.terminate()
            for p in group:
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
        for log in logs:
            log.close()


def test_the_readme_cluster_shares_a_quick_sweep(cluster, tmp_path):
    from dask.distributed import Client
    address, run = cluster
    with Client(address, timeout="60s") as client:
        client.wait_for_workers(2, timeout=120)
        workers = set(client.scheduler_info()["workers"])
        client.get_task_stream()  # installs the scheduler's task-stream record
        t0 = time.time()
        p = subprocess.run(["sh", "-c", run], cwd=ROOT, env=plain_env(RESULTS=str(tmp_path / "cluster")),
                           capture_output=True, text=True, timeout=900)
        assert p.returncode == 0, p.stdout + p.stderr
        stream = [t for t in client.get_task_stream(start=t0) if "run_trial" in t["key"]]
    assert "4 to run" in p.stdout, p.stdout
    ran_on = {}
    for t in stream:
        ran_on.setdefault(t["worker"], set()).add(t["key"])
    assert len(stream) == 4 and set(ran_on) == workers and len(workers) == 2, ran_on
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


def test_a_stopped_sweep_leaves_no_trial_running_on_the_cluster(cluster, tmp_path):
    """Dask cannot stop a running task: each trial asks whether its task is
    still wanted and kills its sim_host when the stopped sweep cancelled it,
    even one whose FMU hangs ignoring SIGINT and SIGTERM (fault kind 13)."""
    address, _ = cluster
    spec = sweep_file(tmp_path, [{"name": "deaf", "fail_kind": 13}])
    results = tmp_path / "results"
    part = results / "faults-quick" / "trials" / "deaf" / "atron-crawler" / "00" / "run.lcmlog.part"
    interrupt_a_hanging_sweep(["run", str(spec), "--quick"], results, part,
                              plain_env(RESULTS=str(results), SCHEDULER=address), start_s=300, leave_s=5)
