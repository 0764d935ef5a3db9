"""The viewer's log converter (viewer/convert_log.py) on real sim_host runs:
shapes from the simulation's geometry placed by the logged poses, resampled
frames, learner states, rewards, events, and its errors."""
from __future__ import annotations

import json
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers import ROOT, fmu_path
import convert_log
import lcm_log

SIM_HOST = ROOT / "build" / "bin" / "sim_host"
CONVERT = [sys.executable, str(ROOT / "viewer" / "convert_log.py")]


def run_trial(tmp, name, robot="atron-crawler", fmu="atron_basic", events="", **keys):
    robot = robot if isinstance(robot, Path) else ROOT / "robots" / f"{robot}.yaml"
    body = {"robot": robot, "fmu": fmu_path(fmu), "period": 7.0,
            "comm_step": 0.05, "iterations": 12, "poses_every": 0.25, **keys}
    exp = tmp / f"{name}.yaml"
    exp.write_text("".join(f"{k}: {v}\n" for k, v in body.items()) + events)
    out = tmp / name
    r = subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return out / "run.lcmlog"


FAULT_EVENTS = "events:\n  - {iteration: 4, fault: x3, angle_deg: 90}\n  - {iteration: 8, reactivate: x3}\n"


@pytest.fixture(scope="module")
def fault_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("viewer_convert")
    log = run_trial(tmp, "fault", events=FAULT_EVENTS)
    meta = convert_log.convert(log, tmp / "view", None, None, SIM_HOST)
    return log, tmp / "view", meta


def arrays(view, meta):
    blob = (view / "data.bin").read_bytes()
    out = {}
    for name, s in meta["sections"].items():
        n = int(np.prod(s["shape"]))
        out[name] = np.frombuffer(blob, dtype=np.dtype(s["dtype"]).newbyteorder("<"), count=n,
                                  offset=s["offset"]).reshape(s["shape"])
    return out


def quat_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def placed_vertices(meta, a, frame):
    """Every shape vertex of the robot at a frame, placed by the logged poses."""
    shapes, pts, part = meta["shapes"], [], 0
    for kinds in shapes["module_parts"]:
        for kind in kinds:
            R = quat_matrix(a["pose_quat"][frame, part].astype(float))
            local = np.array([p for shape in shapes["kinds"][kind] for face in shape for p in face])
            pts.append(local @ R.T + a["pose_pos"][frame, part])
            part += 1
    return np.concatenate(pts)


def test_shapes_are_the_simulation_geometry(fault_run):
    """The part-frame shapes put back at the dump's part poses give the dump's faces."""
    _, _, meta = fault_run
    dump = json.loads(subprocess.run([str(SIM_HOST), "--dump-geometry", str(ROOT / "robots" / "atron-crawler.yaml")],
                                     capture_output=True, text=True, check=True).stdout)
    names = [m["name"] for m in meta["modules"]]
    for s in dump["shapes"]:
        kind = meta["shapes"]["module_parts"][names.index(s["module"])][s["part"]]
        R, pos = np.array(s["R"]).reshape(3, 3), np.array(s["pos"])
        back = [np.array(f) @ R.T + pos for shape in meta["shapes"]["kinds"][kind] for f in shape]
        assert len(back) == len(s["faces"])
        worst = max(np.abs(b - np.array(f)).max() for b, f in zip(back, s["faces"]))
        assert worst < 1e-4, f"{s['module']} part {s['part']} is {worst:.2e} m off the dump"
    assert len(meta["shapes"]["kinds"]) == 2  # the north and south hemisphere of every ATRON
    assert len(meta["shapes"]["connectors"]) == 8 * 8


def placed_connectors(meta, a, frame):
    """(module, index, world position) of every connector at a frame."""
    out = []
    for c in meta["shapes"]["connectors"]:
        part = sum(m["parts"] for m in meta["modules"][:c["module"]]) + c["part"]
        R = quat_matrix(a["pose_quat"][frame, part].astype(float))
        out.append((c["module"], c["index"], R @ np.array(c["pos"]) + a["pose_pos"][frame, part]))
    return out


def test_logged_poses_place_the_robot(fault_run):
    """Shapes and connectors moved by POSES (w, x, y, z quaternions): the robot
    rests on y = 0 and every latched connector meets its partner, in every
    sampled frame."""
    _, view, meta = fault_run
    a = arrays(view, meta)
    dump = json.loads(subprocess.run([str(SIM_HOST), "--dump-geometry", str(ROOT / "robots" / "atron-crawler.yaml")],
                                     capture_output=True, text=True, check=True).stdout)
    names = [m["name"] for m in meta["modules"]]
    latched = {(names.index(c["module"]), c["index"]) for c in dump["connectors"] if c["attached"]}
    assert len(latched) == 16  # the crawler's 8 connections
    for frame in (0, meta["frames"]["frames"] // 2, meta["frames"]["frames"] - 1):
        low = placed_vertices(meta, a, frame)[:, 1].min()
        assert -0.004 < low < 0.004, f"frame {frame}: lowest point at y = {low:.4f} m"
        conns = placed_connectors(meta, a, frame)
        for m, i, p in conns:
            if (m, i) in latched:
                gap = min(np.linalg.norm(p - q) for mm, _, q in conns if mm != m)
                assert gap < 0.003, f"frame {frame}: connector {names[m]}.{i} is {gap * 1000:.1f} mm from any other"


def test_frames_are_the_logged_poses_at_a_fixed_rate(fault_run):
    log, view, meta = fault_run
    a = arrays(view, meta)
    poses = [m for _, ch, m in lcm_log.events(log) if ch == "POSES"]
    assert meta["frames"]["rate"] == pytest.approx(4.0)
    assert meta["frames"]["frames"] == len(poses)
    k = 37
    logged = np.array([xyz for m in poses[k].modules for xyz in m.position])
    assert np.abs(a["pose_pos"][k] - logged).max() < 1e-6
    half = convert_log.convert(log, view.parent / "view8", 8.0, None, SIM_HOST)
    b = arrays(view.parent / "view8", half)
    mid = (np.array([xyz for m in poses[k + 1].modules for xyz in m.position]) + logged) / 2
    assert np.abs(b["pose_pos"][2 * k + 1] - mid).max() < 1e-6
    assert np.allclose(np.linalg.norm(b["pose_quat"], axis=-1), 1, atol=1e-5)


def test_learner_rewards_and_events(fault_run):
    log, view, meta = fault_run
    a = arrays(view, meta)
    learner = [m for _, ch, m in lcm_log.events(log) if ch == "LEARNER"]
    x3 = [m for m in learner if m.module == 2]
    first = meta["learner_index"][2]["first"]
    assert meta["learner_index"][2]["count"] == len(x3)
    assert [int(c) for c in a["learner_choice"][first:first + len(x3), 0]] == [m.choice[0] for m in x3]
    assert np.allclose(a["learner_q"][first + 3], x3[3].q, rtol=1e-6)
    assert np.allclose(a["reward"], lcm_log.velocity(log), rtol=1e-6)
    assert meta["controller"] == {"kind": "actions", "options": ["HomeStop", "RightRotate", "LeftRotate"], "rows": 1}
    fault = [e for e in meta["events"] if e["kind"] == "FAULT"]
    assert fault == [{"t": 28.0, "kind": "FAULT", "module": 2, "detail": "stopped at 90.0 deg"}]
    assert meta["status_changes"] == [{"t": 28.0, "module": 2, "status": "fault"},
                                      {"t": 56.0, "module": 2, "status": "live"}]


def test_gait_table_layout(tmp_path):
    log = run_trial(tmp_path, "mtran", robot="mtran-mini-walker", fmu="mtran_gait_table", period=1.5,
                    comm_step=0.01, iterations=4, poses_every=0.1)
    meta = convert_log.convert(log, tmp_path / "view", None, None, SIM_HOST)
    assert meta["controller"]["kind"] == "gait_table"
    assert meta["controller"]["rows"] == 5 and len(meta["controller"]["options"]) == 3
    assert [m["parts"] for m in meta["modules"]] == [3] * 4
    assert len(meta["shapes"]["kinds"]) == 3  # north block, link, south block


def test_cpg_layout(tmp_path):
    """A CPG controller's LEARNER values are its oscillators, not set-points."""
    log = run_trial(tmp_path, "cpg", fmu="atron_cpg_continuous", iterations=3)
    meta = convert_log.convert(log, tmp_path / "view", None, None, SIM_HOST)
    assert meta["controller"] == {"kind": "cpg", "options": ["reverted", "kept"], "rows": 1}
    a = arrays(tmp_path / "view", meta)
    assert a["learner_q"].shape[1] == 3 + 1  # one actuator's amplitude, offset, phase; phase


def test_no_blending_across_a_reconfiguration(tmp_path):
    log = run_trial(tmp_path, "reconf", iterations=4,
                    events=f"events:\n  - {{iteration: 2, reconfigure: {ROOT / 'robots' / 'atron-quadruped.yaml'}}}\n")
    meta = convert_log.convert(log, tmp_path / "view", 10.0, None, SIM_HOST)
    t_re = next(e["t"] for e in meta["events"] if e["kind"] == "RECONFIGURATION")
    cut = meta["frames"]["cuts"]
    assert cut == [int(np.ceil((t_re - meta["frames"]["t0"]) * 10 - 1e-9))]
    a = arrays(tmp_path / "view", meta)
    before, after = a["pose_pos"][cut[0] - 1], a["pose_pos"][cut[0]]
    assert np.abs(after - before).max() > 0.02  # the rebuilt world, not a blend of the two


def test_conversion_is_deterministic(fault_run, tmp_path):
    log, view, _ = fault_run
    convert_log.convert(log, tmp_path, None, None, SIM_HOST)
    for name in ("run.json", "data.bin"):
        assert (tmp_path / name).read_bytes() == (view / name).read_bytes()


def cli(*args):
    return subprocess.run([*CONVERT, *map(str, args)], capture_output=True, text=True, timeout=120)


def test_errors_name_the_file_and_the_fix(fault_run, tmp_path):
    log, _, _ = fault_run
    r = cli(tmp_path / "none.lcmlog", "--out", tmp_path / "o")
    assert r.returncode == 1 and "none.lcmlog: no such log file" in r.stderr
    junk = tmp_path / "junk.lcmlog"
    junk.write_bytes(b"not a log at all" * 10)
    r = cli(junk, "--out", tmp_path / "o")
    assert r.returncode == 1 and "junk.lcmlog" in r.stderr
    r = cli(log, "--out", tmp_path / "o", "--robot", ROOT / "robots" / "mtran-walker.yaml")
    assert r.returncode == 1 and "fix: view the log with the robot file" in r.stderr
    r = cli(log, "--out", tmp_path / "o", "--rate", "0")
    assert r.returncode == 2 and "--rate" in r.stderr
    assert not (tmp_path / "o" / "run.json").exists()


def test_damaged_log_is_refused(fault_run, tmp_path):
    """A log with an event LCM would skip (a damaged header) is not viewed
    as if whole: the viewer reads through tools/lcm_log's checks."""
    log, _, _ = fault_run
    garbled = tmp_path / "garbled.lcmlog"
    garbled.write_bytes(b"\xff" * 4 + log.read_bytes()[4:])
    r = cli(garbled, "--out", tmp_path / "o")
    assert r.returncode == 1 and "garbled.lcmlog: event 0 is missing" in r.stderr and "fix:" in r.stderr
    assert not (tmp_path / "o" / "run.json").exists()


def test_log_without_poses_is_refused(tmp_path):
    log = run_trial(tmp_path, "noposes", iterations=2, poses_every=0)
    r = cli(log, "--out", tmp_path / "o")
    assert r.returncode == 1 and "poses_every" in r.stderr
    assert not (tmp_path / "o").exists()


def test_no_robot_file_nor_sim_host_needed(fault_run, tmp_path):
    """The shapes come from the log's GEOMETRY: with the robot file gone and
    no sim_host, the log converts to what the robot file gives through
    sim_host --dump-geometry."""
    robot = tmp_path / "copy.yaml"
    shutil.copyfile(ROOT / "robots" / "atron-crawler.yaml", robot)
    log = run_trial(tmp_path, "moved", robot=robot, iterations=2)
    robot.unlink()
    r = cli(log, "--out", tmp_path / "o", "--host", tmp_path / "no-sim-host")
    assert r.returncode == 0, r.stderr
    from_log = json.loads((tmp_path / "o" / "run.json").read_text())["shapes"]
    dumped = convert_log.convert(log, tmp_path / "d", None, ROOT / "robots" / "atron-crawler.yaml", SIM_HOST)["shapes"]
    assert from_log["module_parts"] == dumped["module_parts"] and from_log["robot"] == dumped["robot"]
    assert len(from_log["connectors"]) == len(dumped["connectors"]) == 64
    for a, b in zip(from_log["connectors"], dumped["connectors"]):
        assert (a["module"], a["index"], a["part"], a["male"]) == (b["module"], b["index"], b["part"], b["male"])
        assert np.abs(np.array(a["pos"]) - b["pos"]).max() < 1e-4
    for ka, kb in zip(from_log["kinds"], dumped["kinds"]):
        fa = [np.array(f) for shape in ka for f in shape]
        fb = [np.array(f) for shape in kb for f in shape]
        assert len(fa) == len(fb) and max(np.abs(x - y).max() for x, y in zip(fa, fb)) < 1e-4


def cut_inside_an_event(data: bytes, near: int) -> int:
    """A byte offset inside the data of the event that holds byte `near`,
    found by walking the event headers: where a cut lands must not depend on
    the log's size (its recorded paths, say)."""
    pos = 0
    while True:
        chan_len, data_len = struct.unpack(">ii", data[pos + 20:pos + 28])
        end = pos + 28 + chan_len + data_len
        if end > near:
            return pos + 28 + chan_len + max(1, data_len // 2)
        pos = end


def test_incomplete_log_is_marked(fault_run, tmp_path):
    """An interrupted run's log (no END event) converts with a warning and says so."""
    log, _, _ = fault_run
    cut = tmp_path / "cut.lcmlog"
    data = log.read_bytes()
    cut.write_bytes(data[: cut_inside_an_event(data, len(data) // 2)])
    r = cli(cut, "--out", tmp_path / "o")
    assert r.returncode == 0 and "has no END event" in r.stderr and "the last event is cut off" in r.stderr
    meta = json.loads((tmp_path / "o" / "run.json").read_text())
    assert meta["complete"] is False and 30 < meta["duration_s"] < 60
    assert json.loads((fault_run[1] / "run.json").read_text())["complete"] is True
