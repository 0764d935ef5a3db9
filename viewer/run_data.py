"""A run's LCM log as the arrays the viewer draws from.

Reads the channels a viewer needs (RUN_INFO, GEOMETRY, EVENT, POSES, LEARNER, REWARD)
through tools/lcm_log.py, which checks the whole log and leaves the rest
undecoded, and resamples the part poses onto a fixed frame rate. A reconfiguration
rebuilds the world, so poses are never blended across one: the frame after
it is a cut.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import lcm_log  # noqa: E402
from lcm_log import EVENT_KINDS, LogError  # noqa: E402

WANTED = {"RUN_INFO", "GEOMETRY", "EVENT", "POSES", "LEARNER", "REWARD"}
US = 1e-6


@dataclass
class Poses:
    t: list = field(default_factory=list)
    com: list = field(default_factory=list)
    pos: list = field(default_factory=list)
    quat: list = field(default_factory=list)
    joint: list = field(default_factory=list)
    n_parts: list | None = None
    n_joints: list | None = None


@dataclass
class RunData:
    info: object
    geometry: object       # the GEOMETRY message
    events: list
    poses: Poses
    learner: dict          # module -> list of (t, iteration, choices, q)
    rewards: list          # (t, iteration, reward)


def _add_poses(p: Poses, msg, where: str) -> None:
    parts = [m.n_parts for m in msg.modules]
    joints = [m.n_joints for m in msg.modules]
    if p.n_parts is None:
        p.n_parts, p.n_joints = parts, joints
    elif parts != p.n_parts or joints != p.n_joints:
        raise LogError(f"{where}: POSES changes the robot's parts ({p.n_parts} -> {parts}); "
                       "a viewer needs the same modules throughout")
    # One small float32 array per sample (the page draws float32): a long
    # log's floats as Python objects would take gigabytes.
    p.t.append(msg.sim_utime * US)
    p.com.append(np.array(msg.com, dtype=np.float32))
    p.pos.append(np.array([xyz for m in msg.modules for xyz in m.position], dtype=np.float32))
    p.quat.append(np.array([q for m in msg.modules for q in m.quaternion], dtype=np.float32))
    p.joint.append(np.array([a for m in msg.modules for a in m.joint], dtype=np.float32))


def read(path: Path, on_cut=None) -> RunData:
    """Every message the viewer uses, decoded; LogError names what is wrong.
    lcm_log.events checks the whole log (numbering, channels, every event's
    CRC against its CHECKSUM) and decodes only the wanted channels; a last
    event cut off, or a log without its closing CHECKSUM, goes to on_cut."""
    info, geometry, events, poses, learner, rewards = None, None, [], Poses(), {}, []
    for _, channel, msg in lcm_log.events(path, WANTED, on_cut):
        if channel == "RUN_INFO":
            info = msg
        elif channel == "GEOMETRY":
            geometry = msg
        elif channel == "EVENT":
            events.append(msg)
        elif channel == "POSES":
            _add_poses(poses, msg, f"{path}: POSES at {msg.sim_utime * US:.3f} s")
        elif channel == "LEARNER":
            learner.setdefault(msg.module, []).append(
                (msg.sim_utime * US, msg.iteration, list(msg.choice), list(msg.q)))
        else:
            rewards.append((msg.sim_utime * US, msg.iteration, msg.reward))
    if info is None:
        raise LogError(f"{path}: the log has no RUN_INFO (fix: is this a sim_host run log?)")
    if geometry is None:
        raise LogError(f"{path}: the log has no GEOMETRY (fix: is this a sim_host run log?)")
    if len(poses.t) < 2:
        raise LogError(f"{path}: the log holds {len(poses.t)} POSES samples, a viewer needs at least 2 "
                       "(fix: re-run the trial with `poses_every` > 0 in the experiment file)")
    return RunData(info, geometry, events, poses, learner, rewards)


def event_rows(events: list) -> list[dict]:
    """The events in time order (the host logs an END before a failure of the same step)."""
    rows = [{"t": e.sim_utime * US, "kind": EVENT_KINDS.get(e.kind, f"KIND_{e.kind}"),
             "module": e.module, "detail": e.detail} for e in events]
    return sorted(rows, key=lambda r: r["t"])


def reconfiguration_times(events: list) -> list[float]:
    return [e.sim_utime * US for e in events if EVENT_KINDS.get(e.kind) == "RECONFIGURATION"]


def _nlerp(q0: np.ndarray, q1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Normalised linear blend of quaternions on the short way (w per frame)."""
    sign = np.where(np.sum(q0 * q1, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    q = q0 * (1 - w)[:, None, None] + q1 * sign * w[:, None, None]
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def resample(p: Poses, rate: float, cuts_at: list[float]) -> dict:
    """Poses on frames t0 + k / rate; frames after a cut time are marked."""
    t = np.array(p.t)
    if np.any(np.diff(t) <= 0):
        raise LogError("POSES samples are not in increasing time (fix: re-run the trial)")
    n = int(np.floor((t[-1] - t[0]) * rate + 1e-9)) + 1
    grid = t[0] + np.arange(n) / rate
    i = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 2)
    w = np.clip((grid - t[i]) / (t[i + 1] - t[i]), 0, 1)
    cut_frames = []
    for tc in cuts_at:  # no blending across a rebuilt world: take the side we are on
        across = (t[i] < tc) & (tc <= t[i + 1])
        w[across] = np.where(grid[across] < tc, 0.0, 1.0)
        after = np.nonzero(grid >= tc)[0]
        if len(after):
            cut_frames.append(int(after[0]))
    pos, quat, joint, com = (np.stack(a) for a in (p.pos, p.quat, p.joint, p.com))
    w = w.astype(np.float32)
    lerp = lambda a: a[i] * (1 - w)[:, None] + a[i + 1] * w[:, None]  # noqa: E731
    return {
        "t0": float(t[0]), "rate": rate, "frames": n, "cuts": sorted(set(cut_frames)),
        "pos": (pos[i] * (1 - w)[:, None, None] + pos[i + 1] * w[:, None, None]).astype(np.float32),
        "quat": _nlerp(quat[i], quat[i + 1], w).astype(np.float32),
        "joint": lerp(joint).astype(np.float32),
        "com": lerp(com).astype(np.float32),
    }


def logged_rate(p: Poses) -> float:
    """Frames per second of the log's own sampling (its median interval)."""
    return 1.0 / float(np.median(np.diff(np.array(p.t))))
