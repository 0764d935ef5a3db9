"""The CPG controller FMUs (issue 18): through fmpy, and coupled on the
real bus: two linked modules hold their phase difference; with every
message lost their clocks drift apart, and the log shows it."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from helpers import fmu_path, sim_host
import lcm_log

CPG_IDS = ["atron_cpg_limited", "atron_cpg_continuous", "mtran_cpg"]
MSG_PHASE = 2


def rewards(n: int, period: float, best: float = 0.3) -> np.ndarray:
    """Rewards that prefer amplitude near `best` of its range: the learner
    is fed -|amplitude - best| through fmpy, iteration by iteration."""
    rows = [(0.0, 0.0, 0)] + [((k + 1) * period, 0.01 * ((k * 7) % 5), k + 1) for k in range(n)]
    return np.array(rows, dtype=[("time", float), ("reward", float), ("reward_count", np.int32)])


@pytest.mark.parametrize("fmu_id", CPG_IDS)
def test_commands_stay_within_the_limits_and_runs_repeat(fmu_id):
    path = str(fmu_path(fmu_id))
    period = 1.5 if fmu_id.startswith("mtran") else 7.0
    out = ["command[1]", "phase", "kept", "param[1,1]", "param[1,2]", "lower", "upper"]
    runs = [simulate_fmu(path, stop_time=30 * period, output_interval=0.05, output=out,
                         start_values={"seed": 3, "module_id": 2, "sigma": 0.3}, input=rewards(30, period))
            for _ in range(2)]
    r = runs[0]
    lo, hi = r["lower"][0], r["upper"][0]
    assert lo < 0 < hi
    assert np.all(r["command[1]"] >= lo) and np.all(r["command[1]"] <= hi)
    assert np.all(r["param[1,2]"] - r["param[1,1]"] >= lo - 1e-12)
    assert np.all(r["param[1,2]"] + r["param[1,1]"] <= hi + 1e-12)
    assert len(set(r["param[1,1]"])) > 5, "the learner must change the amplitude"
    assert set(r["kept"]) >= {0, 1}, "some trials kept, some reverted"
    assert np.array_equal(runs[0]["command[1]"], runs[1]["command[1]"]), "same seed, same run"


@pytest.mark.parametrize("fmu_id", CPG_IDS)
def test_evaluations_on_schedule_and_commands_within_the_envelope(fmu_id):
    """Iterations k % eval_every == 0 play the incumbent (greedy 1), every
    other iteration explores; in position drive the learned offsets stay
    within pose +- offset_range * envelope and the commands within pose +-
    envelope (the gait tables' set-points), whatever sigma does."""
    path = str(fmu_path(fmu_id))
    period = 1.5 if fmu_id.startswith("mtran") else 7.0
    pose = 0.2
    out = ["iteration", "greedy", "command[1]", "param[1,2]", "envelope", "offset_range", "drive"]
    r = simulate_fmu(path, stop_time=40 * period, output_interval=0.05, output=out,
                     start_values={"seed": 5, "module_id": 1, "sigma": 0.5, "eval_every": 4, "pose[1]": pose},
                     input=rewards(40, period))
    assert np.array_equal(r["greedy"], (r["iteration"] % 4 == 0).astype(r["greedy"].dtype))
    assert set(r["iteration"]) >= set(range(30))
    env, rng = r["envelope"][0], r["offset_range"][0]
    if r["drive"][0] == 1:  # position: around the pose
        assert np.all(np.abs(r["param[1,2]"] - pose) <= rng * env + 1e-9)
        assert np.all(np.abs(r["command[1]"] - pose) <= env + 1e-9)
        assert np.ptp(r["param[1,2]"]) > 0.5 * rng * env, "sigma 0.5 explores the whole offset range"


TWO_MODULES = """name: atron-pair
description: "two linked joint-limited ATRON modules (test)"
modules:
  - {name: s0, type: atron-limited, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
  - {name: s1, type: atron-limited, pos: [1, 0, 1], rot: [[z, 135]]}
connections:
  - [s0.5, s1.0]
"""


def pair_run(tmp_path, loss: float, run: str = "run"):
    robot = tmp_path / "pair.yaml"
    robot.write_text(TWO_MODULES)
    exp = tmp_path / f"loss{loss}.yaml"
    # detune 0.05: the two clocks differ by up to 10 %, so that losing the
    # links shows within a short run; coupling 1 rad/s holds them together.
    exp.write_text(f"robot: {robot}\nfmu: {fmu_path('atron_cpg_limited')}\nprofile: ussr\n"
                   "period: 7.0\ncomm_step: 0.05\niterations: 20\nposes_every: 0\n"
                   "controller: {detune: 0.05, coupling: 1.0}\n"
                   f"links: {{loss: {loss}}}\n")
    out = tmp_path / f"{run}{loss}"
    sim_host("--experiment", exp, "--seed", 11, "--out", out, "--quiet")
    log = out / "run.lcmlog"
    states = lcm_log.table(log, "LEARNER")
    phase = {}
    for s in states:  # q[0..2] = amplitude, offset, phase of the oscillator; q[3] = reference phase
        phase.setdefault(s["iteration"], {})[s["module"]] = s["q[3]"]
    diffs = [math.remainder(p[1] - p[0], 2 * math.pi) for _, p in sorted(phase.items()) if len(p) == 2]
    return diffs, lcm_log.table(log, "NEIGHBOUR")


def test_two_coupled_modules_keep_their_phase_difference_and_drift_without_messages(tmp_path):
    locked, words = pair_run(tmp_path, 0.0)
    assert len(locked) >= 19
    phase_words = [w for w in words if (w["payload"] >> 24) == MSG_PHASE]
    assert len(phase_words) > 0.9 * 2 * 20 * 7 / 0.05, "each module sends its phase every step"
    first = phase_words[0]["sim_utime"]
    assert sum(w["sim_utime"] == first for w in phase_words) == 16, "first step: all 8 connectors of both"
    later = [w for w in phase_words if w["sim_utime"] > first]
    assert all(w["receiver_module"] >= 0 for w in later), "then only to the latched neighbour"
    # Reference phases locked: the actuators' phases differ by exactly their
    # learned phase difference (plus the detuned pair's lag, <= 0.09 rad).
    assert max(abs(d) for d in locked[2:]) < 0.1, locked
    lost, words = pair_run(tmp_path, 1.0)
    assert all(not w["delivered"] for w in words)
    unwrapped = np.unwrap(lost)
    drift = unwrapped[-1] - unwrapped[0]
    assert abs(drift) > 1.0, f"all messages lost: the clocks must drift apart (drift {drift:.3f} rad)"
    steps = np.diff(unwrapped)
    assert np.all(np.sign(steps) == np.sign(drift)), "a steady drift, one direction, iteration after iteration"


def test_a_cpg_run_repeats_byte_for_byte_and_replays(tmp_path):
    """Same seed, same log; replay re-creates the CPGs from the log and
    matches every PHASE word and every logged phase bit for bit."""
    logs = []
    for name in ("a", "b"):
        pair_run(tmp_path, 0.3, run=name)
        logs.append(tmp_path / f"{name}0.3" / "run.lcmlog")
    assert logs[0].read_bytes() == logs[1].read_bytes()
    r = sim_host("--replay", logs[0])
    assert "replay: no divergence" in r.stdout + r.stderr
