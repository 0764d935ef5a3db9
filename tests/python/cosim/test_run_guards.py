"""What a run's folder and files must withstand (issue 16), through the real
sim_host: paths with quotes and backslashes in summary.json (written with
jansson), an --out too long to hold its files' paths, and two runs into one
folder (a flock on it).  Messages are in tests/bad_inputs/manifest.toml."""
from __future__ import annotations

import json
import subprocess
import time
import tomllib
from pathlib import Path

from helpers import ROOT, SIM_HOST
CASES = {c["name"]: c for c in tomllib.loads((ROOT / "tests/bad_inputs/manifest.toml").read_text())["run_guard"]}


def experiment(tmp_path: Path, iterations: int = 2) -> Path:
    exp = tmp_path / "exp.yaml"
    exp.write_text(f"robot: {ROOT / 'robots/atron-crawler.yaml'}\nfmu: {ROOT / 'build/fmus/atron_basic.fmu'}\n"
                   f"iterations: {iterations}\nposes_every: 0\n")
    return exp


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([str(SIM_HOST), *map(str, args)], cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_summary_holds_any_path(tmp_path):
    """A quote or backslash in a path gave a summary.json that json.load
    refused; jansson escapes it."""
    (tmp_path / ".gaitlearn-root").touch()  # a checkout: paths recorded relative to it
    folder = tmp_path / 'we"ird\\dir'
    folder.mkdir()
    robot = folder / 'ro"b\\ot.yaml'
    robot.write_text((ROOT / "robots/atron-crawler.yaml").read_text())
    out = tmp_path / 'out"\\'
    r = run("--experiment", experiment(tmp_path), "--robot", robot, "--out", out, "--quiet")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["robot"] == str(robot.relative_to(tmp_path)) and summary["outcome"] == "completed"
    assert len(summary["velocity_mps"]) == summary["iterations"] == 2


def test_an_out_folder_too_long_is_refused(tmp_path):
    out = Path("/tmp", *["d" * 200] * 20)
    assert len(str(out)) == 4024
    r = run("--experiment", experiment(tmp_path), "--out", out, "--quiet")
    assert r.returncode == 1 and r.stderr.strip() == "sim_host: " + CASES["out-too-long"]["error"]
    assert not Path("/tmp", "d" * 200).exists()


def test_two_runs_into_one_folder_refuse_each_other(tmp_path):
    out = tmp_path / "run"
    first = subprocess.Popen([str(SIM_HOST), "--experiment", str(experiment(tmp_path, 200)), "--out", str(out),
                              "--quiet"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / "run.lcmlog.part").exists():
        assert time.monotonic() < deadline and first.poll() is None
        time.sleep(0.01)
    second = run("--experiment", experiment(tmp_path), "--out", out, "--quiet", "--overwrite")
    assert second.returncode == 1
    assert second.stderr.strip() == "sim_host: " + CASES["out-in-use"]["error"].replace("{out}", str(out))
    first.terminate()
    first.communicate(timeout=60)
    assert first.returncode == 130  # the first run was not disturbed: it stops only when told
    assert sorted(p.name for p in out.iterdir()) == ["run.lcmlog.part"]
    again = run("--experiment", experiment(tmp_path), "--out", out, "--quiet", "--overwrite")
    assert again.returncode == 0, again.stderr  # the lock went with the first process


def deep_path(base: Path, length: int, name: str) -> Path:
    """A path of exactly `length` characters under base, ending in name."""
    room = length - len(str(base)) - len(name) - 1
    parts, left = [], room
    while left > 0:
        n = min(100, left - 1)
        parts.append("p" * n)
        left -= n + 1
    path = base.joinpath(*parts, name)
    assert len(str(path)) == length, len(str(path))
    return path


def test_long_paths_are_kept_whole_or_refused(tmp_path):
    """A robot path of 300 characters was cut to 255 in the model (and in
    --dump-geometry); an experiment path past its 511 is refused, not cut."""
    (tmp_path / ".gaitlearn-root").touch()  # a checkout: paths recorded relative to it
    robot = deep_path(tmp_path, 300, "robot.yaml")
    robot.parent.mkdir(parents=True)
    robot.write_text((ROOT / "robots/atron-crawler.yaml").read_text())
    out = tmp_path / "out"
    r = run("--experiment", experiment(tmp_path), "--robot", robot, "--out", out, "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "summary.json").read_text())["robot"] == str(robot.relative_to(tmp_path))
    dump = json.loads(run("--dump-geometry", robot).stdout)
    assert dump["file"] == str(robot)
    exp = deep_path(tmp_path, 600, "exp.yaml")
    exp.parent.mkdir(parents=True)
    exp.write_text(experiment(tmp_path).read_text())
    r = run("--experiment", exp, "--out", tmp_path / "out2", "--quiet")
    assert r.returncode == 1
    assert r.stderr.strip() == "sim_host: " + CASES["experiment-path-too-long"]["error"].replace("{file}", str(exp))
