"""Self-reconfiguration as motion during a learning run (event `sequence`):
real FMUs, real ODE, real logs, through the sim_host command line."""
from __future__ import annotations

import json

import yaml

from helpers import ROOT, experiment, sim_host
import lcm_log
SEQUENCE = ROOT / "robots" / "sequences" / "crawler-to-quadruped.yaml"


def run(tmp_path, seq, out="run", iterations=5):
    exp = experiment(tmp_path, iterations=iterations, poses_every=0,
                     events=f"[{{iteration: 2, sequence: {seq}}}]")
    out = tmp_path / out
    sim_host("--experiment", exp, "--seed", 3, "--out", out, "--quiet")
    return out


def kinds(out):
    return [(r["sim_utime"], r["kind_name"], r["module"], r["detail"])
            for r in lcm_log.table(out / "run.lcmlog", "EVENT")]


def test_the_crawler_reconfigures_while_learning(tmp_path):
    out = run(tmp_path, SEQUENCE)
    ev = kinds(out)
    names = [k for _, k, _, _ in ev]
    assert names.count("RECONF_START") == 1 and names.count("RECONF_DONE") == 1, ev
    steps = yaml.safe_load(SEQUENCE.read_text())["steps"]  # one RECONF_STEP each
    assert names.count("RECONF_STEP") == len(steps) == 4 and "RECONF_FAILED" not in names
    assert [d for _, k, _, d in ev if k == "LATCH"] == ["y4.2 latched to y3.1", "x4.2 released from y4.5"]
    start = next(t for t, k, _, _ in ev if k == "RECONF_START")
    done = next(t for t, k, _, _ in ev if k == "RECONF_DONE")
    assert start == 14_000_000 and 11.0 < (done - start) * 1e-6 < 12.5  # turns, latch, release, wait 3 s
    # The one reward broadcast inside the reconfiguration is marked and
    # reaches none of the modules it drives (all eight on the crawler).
    assert [d for _, k, _, d in ev if k == "RECONF_REWARD"] == ["iteration 2"]
    rewards = lcm_log.table(out / "run.lcmlog", "REWARD")
    for r in rewards:
        got = [r[f"received[{i}]"] for i in range(8)]
        assert got == ([0] * 8 if r["iteration"] == 2 else [1] * 8), r
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "completed"
    [rc] = summary["reconfigurations"]
    assert rc["iteration"] == 2 and rc["outcome"] == "done" and 11.0 < rc["duration_s"] < 12.5
    # The controllers replay from the log alone: the withheld rewards are
    # in it as inputs that never came.
    r = sim_host("--replay", out / "run.lcmlog")
    assert "no divergence" in r.stdout


def test_modules_outside_the_sequence_go_on_learning(tmp_path):
    """A sequence that turns only y1: y1 gets no reward while it runs, the
    other seven do, and the run stays deterministic."""
    seq = tmp_path / "y1.yaml"
    seq.write_text("steps:\n  - {turn: {y1: 90}}\n  - {wait: 8}\ntarget:\n  connections:\n" +
                   "".join(f"    - [{a}, {b}]\n" for a, b in (
                       ("x1.7", "x2.4"), ("x1.5", "x3.6"), ("x1.2", "y1.7"), ("x2.6", "x4.5"),
                       ("x2.1", "y2.6"), ("x3.4", "x4.7"), ("x3.1", "y3.4"), ("x4.2", "y4.5"))))
    out = run(tmp_path, seq)
    r2 = next(r for r in lcm_log.table(out / "run.lcmlog", "REWARD") if r["iteration"] == 2)
    assert [r2[f"received[{i}]"] for i in range(8)] == [1, 1, 1, 1, 0, 1, 1, 1]
    assert any(k == "RECONF_DONE" for _, k, _, _ in kinds(out))
    again = run(tmp_path, seq, out="again")
    assert (out / "run.lcmlog").read_bytes() == (again / "run.lcmlog").read_bytes()


def test_a_failing_sequence_is_logged_and_the_run_goes_on(tmp_path):
    bad = tmp_path / "wrong.yaml"
    bad.write_text(SEQUENCE.read_text().replace("x4: -90", "x4: 90"))
    out = run(tmp_path, bad)
    failed = [d for _, k, _, d in kinds(out) if k == "RECONF_FAILED"]
    assert len(failed) == 1 and "step 2 (" in failed[0] and "did not latch y4.2 - y3.1" in failed[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "completed" and summary["iterations"] == 5
    assert summary["reconfigurations"][0]["outcome"] == "failed"


def test_a_sequence_still_running_at_the_end_records_the_time_it_had(tmp_path):
    """Started at iteration 2 of 3 (7 s left), the sequence needs about 9.5 s:
    it is recorded as running for the 7 s it had, not as 0.0 s."""
    out = run(tmp_path, SEQUENCE, iterations=3)
    [rc] = json.loads((out / "summary.json").read_text())["reconfigurations"]
    assert rc == {"iteration": 2, "outcome": "running", "duration_s": 7.0}
