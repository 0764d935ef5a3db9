#!/usr/bin/env python3
"""Convert a sim_host run log into the viewer's data: run.json + data.bin.

    viewer/convert_log.py runs/crawler/run.lcmlog --out runs/crawler/view

run.json holds what is small (the run, modules, shapes from the simulation's
geometry, events, module status changes, controller layout, the sections of
data.bin); data.bin holds the arrays (poses at a fixed rate, centre of mass,
joint angles, learner states, rewards) as little-endian typed arrays that the
page maps without parsing.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
import zipfile
from pathlib import Path

import numpy as np

import geometry
import run_data
from run_data import ROOT, LogError

FORMAT = 1
MAX_DEFAULT_RATE = 30.0
ATRON_ACTIONS = ["HomeStop", "RightRotate", "LeftRotate"]
STATUS_OF_EVENT = {"FAULT": "fault", "REACTIVATION": "live", "FMU_FAILURE": "failed"}


def latches(robot: Path | None, names: list[str], events: list[dict]) -> dict:
    """The latched connector pairs at the start (the robot file's
    connections) and every LATCH event after it, so the page can show which
    latches hold at any time: [male module, connector, female module,
    connector] each, the changes with their time and whether they close."""
    import yaml
    index = {n: i for i, n in enumerate(names)}

    def end(s: str) -> tuple[int, int]:
        m, c = s.rsplit(".", 1)
        return index[m], int(c)
    # The log holds no connection list: the robot file gives it, if it is
    # here (RUN_INFO names it relative to the checkout).
    doc = yaml.safe_load(robot.read_text()) if robot and robot.is_file() else {}
    initial = [[*end(a), *end(b)] for a, b in doc.get("connections", [])]
    changes = []
    for e in events:
        if e["kind"] != "LATCH":
            continue
        a, verb, b = e["detail"].split(" ", 1)[0], e["detail"].split(" ")[1], e["detail"].rsplit(" ", 1)[1]
        changes.append({"t": e["t"], "ends": [*end(a), *end(b)], "on": verb == "latched"})
    return {"initial": initial, "changes": changes}


def controller_layout(fmu: str, learner: dict, n_joints: list[int]) -> dict:
    """How to read LEARNER: one action per module, a gait table per module,
    or CPG oscillators (choice: the last hill-climbing decision; values:
    amplitude, offset, phase of each actuator, then the reference phase,
    controller_fmu/README.md)."""
    path = ROOT / fmu  # RUN_INFO names it relative to the top of the checkout
    if _has_variable(path, "action") or (not path.is_file() and Path(fmu).stem == "atron_basic"):
        return {"kind": "actions", "options": ATRON_ACTIONS, "rows": 1}
    if _has_variable(path, "kept") or (not path.is_file() and "cpg" in Path(fmu).stem):
        return {"kind": "cpg", "options": ["reverted", "kept"], "rows": 1}
    first = next((recs[0] for recs in learner.values() if recs), None)
    if first is None:
        return {"kind": "gait_table", "options": [], "rows": 0}
    n_choices, n_q = len(first[2]), len(first[3])
    module = next(m for m, recs in learner.items() if recs)
    rows = n_choices // max(1, n_joints[module])
    setpoints = n_q // max(1, n_choices)
    return {"kind": "gait_table", "rows": rows, "options": [f"set-point {s + 1}" for s in range(setpoints)]}


def _has_variable(fmu: Path, name: str) -> bool:
    if not fmu.is_file():
        return False
    with zipfile.ZipFile(fmu) as z:
        return f'name="{name}"' in z.read("modelDescription.xml").decode("utf-8", "replace")


def status_changes(events: list[dict]) -> list[dict]:
    return [{"t": e["t"], "module": e["module"], "status": STATUS_OF_EVENT[e["kind"]]}
            for e in events if e["kind"] in STATUS_OF_EVENT and e["module"] >= 0]


def learner_arrays(learner: dict, n_modules: int) -> tuple[dict, list[dict]]:
    """All LEARNER records, module by module, padded to one width."""
    recs = [(m, r) for m in range(n_modules) for r in learner.get(m, [])]
    width_c = max((len(r[2]) for _, r in recs), default=0)
    width_q = max((len(r[3]) for _, r in recs), default=0)
    choice = np.full((len(recs), width_c), -1, dtype=np.int16)
    q = np.full((len(recs), width_q), np.nan, dtype=np.float32)
    for k, (_, r) in enumerate(recs):
        choice[k, :len(r[2])] = r[2]
        q[k, :len(r[3])] = r[3]
    index, at = [], 0
    for m in range(n_modules):
        n = len(learner.get(m, []))
        index.append({"first": at, "count": n})
        at += n
    arrays = {
        "learner_t": np.array([r[0] for _, r in recs], dtype=np.float64),
        "learner_iteration": np.array([r[1] for _, r in recs], dtype=np.int32),
        "learner_choice": choice,
        "learner_q": q,
    }
    return arrays, index


def pack(arrays: dict) -> tuple[bytes, dict]:
    """Arrays laid end to end at 8-byte boundaries, with their places."""
    blob, sections = bytearray(), {}
    for name, a in arrays.items():
        a = np.ascontiguousarray(a, dtype=a.dtype.newbyteorder("<"))
        blob += b"\0" * (-len(blob) % 8)
        sections[name] = {"offset": len(blob), "dtype": a.dtype.name, "shape": list(a.shape)}
        blob += a.tobytes()
    return bytes(blob), sections


def convert(log: Path, out: Path, rate: float | None, robot: Path | None, host: Path) -> dict:
    """The viewer's data for a log: shapes from its GEOMETRY (no robot file
    nor sim_host needed), or from `sim_host --dump-geometry robot` when a
    robot file is given."""
    run = run_data.read(log, on_cut=lambda why: print(f"convert_log: warning: {why}", file=sys.stderr))
    info = run.info
    names = [n for n in info.module_names]
    if robot is None:
        shapes = geometry.from_log(run.geometry, names, info.robot)
    else:
        shapes = geometry.shapes_for(geometry.dump(host, robot), names)
    parts = [len(p) for p in shapes["module_parts"]]
    if parts != run.poses.n_parts:
        raise LogError(f"{log}: the log's modules have {run.poses.n_parts} parts but {robot or 'its GEOMETRY'} "
                       f"builds {parts} (fix: view the log without --robot, or with the robot file it was made with)")
    events = run_data.event_rows(run.events)
    complete = any(e["kind"] == "END" for e in events)
    if not complete:
        print(f"convert_log: warning: {log} has no END event: the run did not finish (interrupted?); "
              "converting what it holds", file=sys.stderr)
    frames = run_data.resample(run.poses, rate or min(run_data.logged_rate(run.poses), MAX_DEFAULT_RATE),
                               run_data.reconfiguration_times(run.events))
    learner, learner_index = learner_arrays(run.learner, len(names))
    rewards = np.array(run.rewards, dtype=np.float64).reshape(-1, 3)
    blob, sections = pack({
        "pose_pos": frames["pos"], "pose_quat": frames["quat"], "joint": frames["joint"],
        "com": frames["com"], **learner,
        "reward_t": rewards[:, 0].copy(), "reward_iteration": rewards[:, 1].astype(np.int32),
        "reward": rewards[:, 2].astype(np.float32),
    })
    meta = {
        "format": FORMAT,
        "log": str(log), "complete": complete, "robot": shapes["robot"], "robot_file": str(info.robot), "fmu": info.fmu,
        "experiment": info.experiment, "seed": info.seed, "period_s": info.period_s,
        "comm_step_s": info.comm_step_s, "iterations_planned": info.iterations,
        "modules": [{"name": n, "parts": parts[m], "joints": run.poses.n_joints[m],
                     "type": "M-TRAN III" if parts[m] == 3 else "ATRON"} for m, n in enumerate(names)],
        "frames": {k: frames[k] for k in ("t0", "rate", "frames", "cuts")},
        "duration_s": frames["t0"] + (frames["frames"] - 1) / frames["rate"],
        "shapes": shapes, "events": events, "status_changes": status_changes(events),
        "controller": controller_layout(info.fmu, run.learner, run.poses.n_joints),
        "latches": latches(robot or ROOT / info.robot, names, events),
        "learner_index": learner_index, "sections": sections, "data_bytes": len(blob),
    }
    out.mkdir(parents=True, exist_ok=True)
    _write_atomic(out / "data.bin", blob)
    _write_atomic(out / "run.json", json.dumps(meta, separators=(",", ":")).encode())
    return meta


def _write_atomic(path: Path, data: bytes) -> None:
    part = path.with_name(path.name + ".part")
    part.write_bytes(data)
    os.replace(part, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", type=Path)
    ap.add_argument("--out", type=Path, required=True, help="folder for run.json and data.bin")
    ap.add_argument("--rate", type=float, help="frames per second (default: the log's POSES rate, "
                    f"at most {MAX_DEFAULT_RATE:g})")
    ap.add_argument("--robot", type=Path, help="draw with this robot file's geometry (through sim_host) "
                    "instead of the log's GEOMETRY")
    ap.add_argument("--host", type=Path, default=ROOT / "build" / "bin" / "sim_host")
    a = ap.parse_args(argv)
    if a.rate is not None and not 0 < a.rate <= 1000:
        ap.error(f"--rate {a.rate:g} is outside (0, 1000] frames per second")
    t0 = time.perf_counter()
    try:
        meta = convert(a.log, a.out, a.rate, a.robot, a.host)
    except (LogError, geometry.GeometryError) as exc:
        print(f"convert_log: error: {exc}", file=sys.stderr)
        return 1
    print(f"convert_log: {a.log} -> {a.out}: {meta['frames']['frames']} frames at "
          f"{meta['frames']['rate']:g}/s, {meta['duration_s']:.1f} s, {len(meta['events'])} events, "
          f"{meta['data_bytes'] / 1e6:.1f} MB, in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
