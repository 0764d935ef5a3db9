"""The fall watch in real runs (sim_host/cosim/cs_falls.h): upside down for
every robot, the authors' fall test of the M-TRAN robot files."""
from __future__ import annotations

import json
import re

from helpers import ROOT, experiment, sim_host
import lcm_log
def summary(run):
    return json.loads((run / "summary.json").read_text())


def events(run, *kinds):
    return [e for e in lcm_log.table(run / "run.lcmlog", "EVENT") if e["kind_name"] in kinds]


def on_its_back(src, dst):
    """The robot file turned 180 deg about the world x axis (each module's
    rotation gets [x, 180], each position (x, y, z) becomes (x, -y, -z)),
    declaring its up as built [0, -1, 0]: a robot lying on its back."""
    out = []
    for line in src.read_text().splitlines():
        m = re.match(r"(.*pos: \[)([^\]]*)(\], rot: \[)(.*)(\]\}.*)$", line)
        if m:
            x, y, z = (float(v) for v in m.group(2).split(","))
            line = f"{m.group(1)}{x:g}, {-y:g}, {-z:g}{m.group(3)}{m.group(4)}, [x, 180]{m.group(5)}"
        out.append(line)
    dst.write_text("\n".join(out) + "\nparameters: {up: [0, -1, 0]}\n")
    return dst


def test_an_atron_robot_on_its_back_is_reported_upside_down(tmp_path):
    robot = on_its_back(ROOT / "robots" / "atron-quadruped.yaml", tmp_path / "on-its-back.yaml")
    exp = experiment(tmp_path, robot=robot, iterations=3, poses_every=0)
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    s = summary(tmp_path / "run")
    got = events(tmp_path / "run", "UPSIDE_DOWN", "UPRIGHT")
    assert [e["kind_name"] for e in got] == ["UPSIDE_DOWN"], got
    assert got[0]["sim_utime"] == 3_050_000 and "upside down since 0.05 s" in got[0]["detail"], got
    assert s["upside_down_episodes"] == 1 and abs(s["upside_down_s"] - 20.95) < 1e-6, s
    assert s["max_up_tilt_deg"] > 170 and s["outcome"] == "completed"


def test_stop_on_fall_ends_an_atron_trial_when_it_is_upside_down(tmp_path):
    """stop_on_fall: true on a robot with endless joints is the upside-down
    test: the quadruped on its back ends "fell" when the watch holds it
    upside down (3.05 s), with the FALL event saying which test."""
    robot = on_its_back(ROOT / "robots" / "atron-quadruped.yaml", tmp_path / "on-its-back.yaml")
    exp = experiment(tmp_path, robot=robot, iterations=3, poses_every=0, stop_on_fall="true")
    r = sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet", check=False)
    assert r.returncode == 3, r.stderr
    s = summary(tmp_path / "run")
    assert s["outcome"] == "fell" and s["iterations"] == 0 and s["stop_on_fall"] == "true", s
    [fall] = events(tmp_path / "run", "FALL")
    assert fall["sim_utime"] == 3_050_000, fall
    assert fall["detail"] == "the robot is upside down (our fall test for endless joints)"


def test_stop_on_fall_does_not_end_the_crawlers_gait(tmp_path):
    """Issue 31 item 10: the tilt test saw the crawler "fallen" at 2.6 s (its
    hemispheres turn all the way round) and stop_on_fall: true ended every
    trial there, after 0 iterations; the upside-down test lets it learn."""
    exp = experiment(tmp_path, iterations=30, poses_every=0, stop_on_fall="true", profile="ussr-asran")
    sim_host("--experiment", exp, "--seed", 1, "--out", tmp_path / "run", "--quiet")
    s = summary(tmp_path / "run")
    assert s["outcome"] == "completed" and s["iterations"] == 30, s
    assert s["tilt_fell_at_s"] is not None and s["tilt_fell_at_s"] < 7, s  # what used to end it
    assert not events(tmp_path / "run", "FALL")


def test_the_crawlers_make_run_is_never_upside_down(tmp_path):
    """`make run` (crawler-learning.yaml, 250 iterations): the crawler's body
    rolls, its hemispheres turn all the way round, and it is not upside down.
    Measured: its up axis (ph_world_up_tilt) tilts at most 23 deg (seed 1),
    while the mean of its parts' up axes is past 120 deg 27 % of the time."""
    exp = ROOT / "tools" / "experiments" / "crawler-learning.yaml"
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    s = summary(tmp_path / "run")
    assert s["iterations"] == 250 and s["upside_down_s"] == 0 and s["upside_down_episodes"] == 0, s
    assert s["max_up_tilt_deg"] < 60, s
    assert not events(tmp_path / "run", "UPSIDE_DOWN", "UPRIGHT")
    assert s["authors_fall_test"] == {"kind": "none"} and s["authors_fell"] is None
