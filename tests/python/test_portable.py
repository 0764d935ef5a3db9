"""Runs do not depend on where the checkout is nor on the working directory
(issue 17): two clones of this repository's HEAD at paths of different
lengths, built with the same venv, run the same short experiment from
different working directories and give byte-identical logs, summaries and
FMUs; a log replays from anywhere with its robot and experiment files
moved away, and so do its re-recordings by lcm-logplayer and lcm-logger."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT

VENV = (ROOT / ".venv").resolve()
EXPERIMENT = "tools/experiments/crawler-learning.yaml"
# LCM's tools go to no network: file:// URLs only, memq:// if anything defaults.
LCM_ENV = {**os.environ, "LCM_DEFAULT_URL": "memq://"}


def sh(cmd, cwd, **kw):
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True,
                       timeout=900, **kw)
    assert r.returncode == 0, f"{cmd}: {r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def clones(tmp_path_factory):
    base = tmp_path_factory.mktemp("portable")
    a, b = base / "a", base / "a-much-longer-checkout-path" / "second" / "b"
    for c in (a, b):
        c.parent.mkdir(parents=True, exist_ok=True)
        sh(["git", "clone", "--quiet", "--no-hardlinks", ROOT, c], base)
        sh(["nice", "make", "-j2", f"VENV={VENV}", "all"], c)
    return a, b


@pytest.fixture(scope="module")
def runs(clones):
    """The same trial in each clone: from the top of a, and from b/tools
    with paths relative to there."""
    a, b = clones
    sh([a / "build/bin/sim_host", "--experiment", EXPERIMENT, "--iterations", "3", "--out", "runs/p",
        "--quiet"], a)
    sh(["../build/bin/sim_host", "--experiment", "experiments/crawler-learning.yaml", "--iterations",
        "3", "--out", b / "runs/p", "--quiet"], b / "tools")
    return a / "runs/p", b / "runs/p"


def test_fmus_are_byte_identical(clones):
    a, b = clones
    for fmu in sorted((a / "build/fmus").glob("*.fmu")):
        assert fmu.read_bytes() == (b / "build/fmus" / fmu.name).read_bytes(), fmu.name
        assert str(a).encode() not in fmu.read_bytes()


def test_logs_and_summaries_are_byte_identical(clones, runs):
    ra, rb = runs
    for name in ("run.lcmlog", "summary.json"):
        data = (ra / name).read_bytes()
        assert data == (rb / name).read_bytes(), name
        assert b"/tmp" not in data and str(ROOT).encode() not in data, name
    assert b'"robot": "robots/atron-crawler.yaml"' in (ra / "summary.json").read_bytes()


def replay(host, log, cwd):
    r = subprocess.run([str(host), "--replay", str(log)], cwd=cwd, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0 and "replay: no divergence" in r.stdout, r.stdout + r.stderr
    return r.stdout


def test_replay_from_elsewhere_with_the_files_moved(clones, runs, tmp_path):
    """The robot and experiment come from the log's texts, the FMU from its
    recorded path in the checkout of sim_host, checked by its sha256."""
    _, b = clones
    for f in ("robots/atron-crawler.yaml", EXPERIMENT):
        (b / f).rename(tmp_path / Path(f).name)
    try:
        log = tmp_path / "moved.lcmlog"
        shutil.copyfile(runs[1] / "run.lcmlog", log)
        out = replay(b / "build/bin/sim_host", log, tmp_path)
        assert "from the log's texts" in out and "sha256 checked" in out
    finally:
        (tmp_path / "atron-crawler.yaml").rename(b / "robots/atron-crawler.yaml")
        (tmp_path / "crawler-learning.yaml").rename(b / EXPERIMENT)


def test_rerecorded_logs_replay(clones, runs, tmp_path):
    """lcm-logplayer and lcm-logger stamp events with wall-clock times;
    replay goes by the simulated time inside the messages."""
    a, _ = clones
    log = runs[0] / "run.lcmlog"
    played, logged = tmp_path / "played.lcmlog", tmp_path / "logged.lcmlog"
    sh([VENV / "bin/lcm-logplayer", "-s", "0", "-l", f"file://{played}?mode=w", log], tmp_path, env=LCM_ENV)
    sh([VENV / "bin/lcm-logger", "-f", f"--lcm-url=file://{log}?speed=0", logged], tmp_path, env=LCM_ENV)
    for copy in (played, logged):
        assert copy.stat().st_size == log.stat().st_size and copy.read_bytes() != log.read_bytes()
        replay(a / "build/bin/sim_host", copy, tmp_path)
