"""The reward of an iteration, as the paper defines it and sim_host/cosim/
cs_run.h says: the distance the robot's centre of mass moved in the last T
seconds, divided by T; with `reward_distance: horizontal` (the default) the
vertical part of the motion earns nothing (a bob is no travel), with `3d` it
counts.  The expectation is computed here from the centre of mass the log
records at each boundary (REWARD.com, and POSES at t = 0), not read from the
host's own reward.  Part of `make mutate`'s cosim suites (tools/mutate)."""
from __future__ import annotations

import json
import math

import pytest

import lcm_log

from helpers import experiment, sim_host
T = 2.0


def run(tmp_path, **extra):
    exp = experiment(tmp_path, period=T, iterations=6, **extra)
    sim_host("--experiment", exp, "--seed", 3, "--out", tmp_path / "run", "--quiet")
    log = tmp_path / "run" / "run.lcmlog"
    rewards = lcm_log.table(log, "REWARD")
    start = next(p for p in lcm_log.table(log, "POSES") if p["sim_utime"] == 0)
    coms = [[start[f"com[{k}]"] for k in range(3)]] + [[r[f"com[{k}]"] for k in range(3)] for r in rewards]
    return rewards, coms


def test_reward_is_the_horizontal_displacement_of_the_centre_of_mass_over_T(tmp_path):
    rewards, coms = run(tmp_path)
    assert [r["iteration"] for r in rewards] == list(range(6))
    bob = 0.0
    for k, r in enumerate(rewards):
        (x0, y0, z0), (x1, y1, z1) = coms[k], coms[k + 1]
        assert r["sim_utime"] == round((k + 1) * T * 1e6), "the reward comes at the end of its iteration"
        assert r["window_s"] == T
        assert r["reward"] == pytest.approx(math.hypot(x1 - x0, z1 - z0) / T, rel=1e-9, abs=1e-15), \
            f"iteration {k}"
        bob = max(bob, abs(y1 - y0) / max(math.hypot(x1 - x0, z1 - z0), 1e-12))
    # the crawler's centre of mass bobs: the vertical part is big enough here
    # that counting it would show (y is up)
    assert bob > 1e-3, f"setup: the vertical motion is too small to tell ({bob:g})"


def test_3d_reward_counts_the_vertical_motion(tmp_path):
    rewards, coms = run(tmp_path, reward_distance="3d")
    for k, r in enumerate(rewards):
        assert r["reward"] == pytest.approx(math.dist(coms[k], coms[k + 1]) / T, rel=1e-9, abs=1e-15)


def test_the_summary_velocities_are_the_rewards(tmp_path):
    rewards, _ = run(tmp_path)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["velocity_mps"] == [r["reward"] for r in rewards]
    assert summary["period_s"] == T
