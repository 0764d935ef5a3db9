"""Runs do not depend on where the checkout is nor on the working directory
(issue 17): two clones of this repository's HEAD at paths of different
lengths run the same short experiment from different working directories
and give byte-identical logs, summaries and FMUs; a log replays from
anywhere with its robot and experiment files moved away, and so do its
re-recordings by lcm-logplayer and lcm-logger.  The first clone starts as
a new user's does (issue 31): `make run` in a fresh clone, which makes its
own venv, prints no error line; the second is built with this checkout's
venv, so the FMUs' bytes depend neither on the checkout's path nor on the
venv's."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from helpers import ROOT

VENV = (ROOT / ".venv").resolve()
EXPERIMENT = "tools/experiments/crawler-learning.yaml"
# what a fresh clone's `make run` must not print (it printed ".venv/bin/python:
# No such file or directory" seven times when the Makefile ran the venv's
# Python before the venv existed)
NOISE = re.compile(r"(?i)no such file|\berror\b|not found|warning")
# LCM's tools go to no network: file:// URLs only, memq:// if anything defaults.
LCM_ENV = {**os.environ, "LCM_DEFAULT_URL": "memq://"}


def sh(cmd, cwd, timeout=900, **kw):
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout, **kw)
    assert r.returncode == 0, f"{cmd}: {r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def clones(tmp_path_factory):
    base = tmp_path_factory.mktemp("portable")
    a, b = base / "a", base / "a-much-longer-checkout-path" / "second" / "b"
    for c in (a, b):
        c.parent.mkdir(parents=True, exist_ok=True)
        sh(["git", "clone", "--quiet", "--no-hardlinks", ROOT, c], base)
    env = {k: v for k, v in os.environ.items() if k not in ("VENV", "MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    # its own venv, from nothing: 17.6 min under load (README), most of it pip
    run = sh(["make", "-j2", "run"], a, timeout=3600, env=env)
    noise = [line for line in (run.stdout + run.stderr).splitlines() if NOISE.search(line)]
    assert noise == [], noise
    sh(["make", "-j2", f"VENV={VENV}", "all"], b, env=env)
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
    # `make` built the Python LCM types too: the log reader works at once.
    a = clones[0]
    table = sh([VENV / "bin/python", a / "tools/lcm_log.py", ra / "run.lcmlog", "--table", "REWARD"], a)
    assert len(table.stdout.splitlines()) == 4  # the header and 3 iterations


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


SWEEP_TRIAL = """
import json, sys
from pathlib import Path
from sweep import runner, spec, trial
sweep = spec.load(sys.argv[1], quick=True)
root = Path(sys.argv[2])
group = runner.groups_of(sweep, root, True)[0]
rec = trial.run_trial(group.task(root, 0, True))
print(json.dumps({"folder": str(group.folder(root, 0)), "outcome": rec["outcome"]}))
"""


def sweep_trial(clone: Path, sweep_file: Path) -> Path:
    # the shared venv's sweep package is ROOT's tools/: the clone's own first
    r = sh([VENV / "bin/python", "-c", SWEEP_TRIAL, sweep_file, clone / "results-test"], clone,
           env={**os.environ, "PYTHONPATH": str(clone / "tools")})
    return Path(json.loads(r.stdout.splitlines()[-1])["folder"]) / "run.lcmlog"


def test_a_sweep_trial_is_the_same_at_two_checkouts_and_viewable(clones, tmp_path):
    """A trial of the paper's fig3 sweep on its rebuild-the-world path
    (shortened to 4 iterations, the reconfiguration at 1) gives byte-identical logs in both clones, carries
    low-rate poses, and converts for the viewer with its robot files gone
    and no sim_host."""
    a, b = clones
    sweep_file = tmp_path / "short.yaml"
    sweep_file.write_text("name: short\nanalysis: fig3\nconditions:\n"
                          "  - {label: learning, experiment: tools/experiments/fig3-learning-rebuild.yaml,\n"
                          "     robots: [robots/atron-crawler.yaml], trials: 1}\n"
                          "quick: {trials: 1, iterations: 4}\n")
    log_a, log_b = sweep_trial(a, sweep_file), sweep_trial(b, sweep_file)
    assert log_a.read_bytes() == log_b.read_bytes()
    assert str(a).encode() not in log_a.read_bytes()
    view = tmp_path / "view"
    moved = [a / "robots/atron-crawler.yaml", a / "robots/atron-quadruped.yaml"]
    for f in moved:
        f.rename(tmp_path / f.name)
    try:
        r = subprocess.run([str(VENV / "bin/python"), str(a / "viewer/convert_log.py"), str(log_a),
                            "--out", str(view), "--host", str(tmp_path / "no-sim-host")],
                           capture_output=True, text=True, timeout=300)
    finally:
        for f in moved:
            (tmp_path / f.name).rename(f)
    assert r.returncode == 0, r.stderr
    meta = json.loads((view / "run.json").read_text())
    assert meta["frames"]["rate"] == 1.0 and meta["frames"]["frames"] >= 28
    # named from the results folder (its marker), not through it from the checkout
    assert meta["experiment"] == "short-quick/experiments/learning.yaml"
    assert any(e["kind"] == "RECONFIGURATION" and e["detail"] == "robots/atron-quadruped.yaml"
               for e in meta["events"])
