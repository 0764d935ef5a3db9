"""The physics FMU (physics_fmu/, `make physics-fmu`): fmuCheck-style checks
and agreement with sim_host's own physics on the same scripted commands."""
from __future__ import annotations

import math
import subprocess
import zipfile

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from helpers import ROOT
from physics_fmu import PhysicsFmu, fmu_path

SIM_HOST = ROOT / "build" / "bin" / "sim_host"
CRAWLER = ROOT / "robots" / "atron-crawler.yaml"
DEG = math.pi / 180.0  # the gait files' factor (gt_gait.c: v * (pi / 180))
# A scripted gait of constant joint speeds (deg/s) per module of the crawler.
SPEEDS = {"x1": 60, "x2": -45, "x3": 30, "x4": -60, "y1": 20, "y2": -20, "y3": 45, "y4": -30}
NAMES = list(SPEEDS)


@pytest.fixture(scope="module")
def fmu():
    path = fmu_path("atron-crawler")
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make physics-fmu` (make test does it)")
    f = PhysicsFmu(path)
    yield f
    f.close()


def drive(p, speeds=SPEEDS):
    for m, name in enumerate(NAMES):
        p.command(m, 0, 0, speeds[name] * DEG)


def test_validates_and_is_path_independent():
    path = fmu_path("atron-crawler")
    assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        blob = b"".join(z.read(n) for n in names)
    assert "resources/robot.yaml" in names and "resources/profile" in names
    assert {"binaries/linux64/libode.so.8", "binaries/linux64/libccd.so.2"} <= set(names)
    # No path of this machine: the checkout's nor the venv's.
    for where in {str(ROOT), str(ROOT.resolve()), "/home/", "/work/"}:
        assert where.encode() not in blob, where


def trajectory(p, seconds, h=0.05):
    out = []
    for _ in range(round(seconds / h)):
        p.step(h)
        out.append(tuple(p.com()) + tuple(p.reals([f"angle[{m},1]" for m in (1, 5)])))
    return out


def test_two_instances_in_one_process(fmu):
    solo = fmu.instance("solo", period=1.0)
    drive(solo)
    ref = trajectory(solo, 3.0)
    solo.free()
    a, b = fmu.instance("a", period=1.0), fmu.instance("b", period=1.0)
    drive(a)
    drive(b, {n: -s for n, s in SPEEDS.items()})
    ta, tb = [], []
    for _ in range(60):  # interleaved
        ta += trajectory(a, 0.05)
        tb += trajectory(b, 0.05)
    assert ta == ref
    assert tb != ref
    a.free()
    b.free()


def test_state_restore_gives_the_same_trajectory(fmu):
    p = fmu.instance("p", period=1.0)
    drive(p)
    trajectory(p, 2.0)
    state = p.slave.getFMUstate()
    blob = p.slave.serializeFMUstate(state)
    t0 = p.t
    first = trajectory(p, 3.0)
    rewards = p.ints(["reward_count"]) + p.reals(["reward"])
    p.slave.setFMUstate(state)
    p.t = t0
    assert trajectory(p, 3.0) == first
    # Serialised, into a fresh instance in the same process.
    q = fmu.instance("q", period=1.0)
    q.slave.setFMUstate(q.slave.deSerializeFMUstate(blob))
    q.t = t0
    assert trajectory(q, 3.0) == first
    assert q.ints(["reward_count"]) + q.reals(["reward"]) == rewards == [5, rewards[1]]
    p.slave.freeFMUstate(state)
    p.free()
    q.free()


def test_damaged_state_is_refused(fmu):
    p = fmu.instance("p", period=1.0)
    blob = bytearray(p.slave.serializeFMUstate(p.slave.getFMUstate()))
    blob[-8:] = b"\xff" * 8  # the broad phase's order: no permutation
    with pytest.raises(FMICallException, match="error"):
        p.slave.deSerializeFMUstate(bytes(blob))
    p.slave.freeInstance()


def test_agrees_with_sim_host_physics_only(fmu, tmp_path):
    """sim_host --physics-only drives the same speeds (a gait file); its COM
    trace (every 0.1 s, 9 digits) is the FMU's, digit for digit."""
    gait = tmp_path / "speeds.yaml"
    gait.write_text("name: speeds\nperiod: 7\nentries:\n" + "".join(
        f"  - {{modules: {n}, velocity_dps: {s}}}\n" for n, s in SPEEDS.items()))
    trace = tmp_path / "com.csv"
    run = subprocess.run([str(SIM_HOST), "--physics-only", "--robot", str(CRAWLER), "--gait",
                          str(gait), "--duration", "14", "--trace", str(trace)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    rows = trace.read_text().splitlines()[1:]
    p = fmu.instance("p", period=7.0)
    drive(p)
    mine = [f"{0.0:.3f},{','.join(f'{c:.9g}' for c in p.com())}"]
    for _ in range(len(rows) - 1):
        p.step(0.1)
        mine.append(f"{p.t:.3f},{','.join(f'{c:.9g}' for c in p.com())}")
    assert len(rows) == 140
    assert mine == rows
    # The FMU's reward of the two 7-s iterations is the COM's travel over T.
    p.step(0.1)
    assert p.ints(["reward_count"]) == [2]
    assert p.reals(["reward"])[0] > 0
    p.free()


def test_bad_step_size_is_an_error(fmu):
    p = fmu.instance("p")
    with pytest.raises(FMICallException, match="error"):
        p.step(0.015)
    p.slave.freeInstance()
