"""The module poses the run log records (POSES, lcm_types/module_pose_t.lcm:
"quaternion w, x, y, z" of each part's rotation): every quaternion is a
unit one, and a module placed turned (by 180 deg about x, y or z, alone
or with a turn about the vertical, y, so that it rests as placed) has, at
t = 0, the rotation of the same module placed unturned composed with that
turn (Hamilton product, up to the sign a quaternion may take, and to the
few mrad by which the world's settling differs).  The turns reach every
branch of a rotation-to-quaternion conversion, the combined ones its
off-diagonal terms.  Part of `make mutate`'s cosim suites (tools/mutate)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import lcm_log

from helpers import experiment, sim_host
def first_poses(tmp_path, name, turns):
    robot = tmp_path / f"{name}.yaml"
    turn = ", rot: [" + ", ".join(f"[{a}, {d}]" for a, d in turns) + "]" if turns else ""
    robot.write_text(f"name: {name}\nmodules:\n  - {{name: a, type: atron, pos: [0, 0, 0]{turn}}}\n")
    exp = experiment(tmp_path, name=f"exp-{name}", robot=robot, period=1.0, iterations=2)
    sim_host("--experiment", exp, "--seed", 1, "--out", tmp_path / name, "--quiet")
    poses = [m for _, _, m in lcm_log.events(tmp_path / name / "run.lcmlog", {"POSES"})]
    return poses


def hamilton(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def turn_quaternion(turns):
    """rot's turns about the world axes, first to last (robots/README.md)."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for axis, deg in turns:
        h = math.radians(deg) / 2
        t = np.zeros(4)
        t[0], t["xyz".index(axis) + 1] = math.cos(h), math.sin(h)
        q = hamilton(t, q)
    return q


TURNS = {"x": [("x", 180)], "y": [("y", 180)], "z": [("z", 180)],
         "y40-x180": [("y", 40), ("x", 180)], "x180-y130": [("x", 180), ("y", 130)],
         "z180-y-70": [("z", 180), ("y", -70)]}


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    return first_poses(tmp_path_factory.mktemp("plain"), "plain", None)


@pytest.mark.parametrize("name", TURNS)
def test_a_turned_module_logs_the_turn_composed_with_its_rotation(tmp_path, plain, name):
    turned = first_poses(tmp_path, f"turned-{name}", TURNS[name])
    assert turned[0].sim_utime == 0 and plain[0].sim_utime == 0
    a, b = plain[0].modules[0], turned[0].modules[0]
    assert a.n_parts == b.n_parts == 2
    for p in range(a.n_parts):
        want = hamilton(turn_quaternion(TURNS[name]), a.quaternion[p])
        got = np.array(b.quaternion[p])
        # 5e-3: the world settles its contacts before t = 0, a turned module a little differently
        assert min(np.abs(got - want).max(), np.abs(got + want).max()) < 5e-3, \
            f"part {p}: {got} against {want}"
    for poses in (plain, turned):
        for m in poses:
            for mod in m.modules:
                for q in mod.quaternion:
                    assert math.fsum(x * x for x in q) == pytest.approx(1.0, abs=1e-12)
