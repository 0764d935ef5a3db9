"""Fig. 3's analysis (tools/sweep/experiments/fig3.py) on records with known
answers: the transients of each event as paired differences with 95 %
intervals, the recovery, learning against random, the verdicts by the one
rule, and the fault's ablation table from an ablation file."""
from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from sweep.experiments import fig3

EVENTS = [{"iteration": 250, "sequence": "s.yaml"}, {"iteration": 500, "fault": "y3", "angle_deg": 90},
          {"iteration": 750, "reactivate": "y3"}]


def trials(levels, n=10, noise=0.001, seed=0):
    """n trials of 1000 iterations, velocity (m/s) levels[i] on iterations
    [a, b) given as (a, b, level) plus Gaussian noise."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        v = np.zeros(1000)
        for a, b, level in levels:
            v[a:b] = level
        out.append({"velocity_mps": list(v + rng.normal(0, noise, 1000))})
    return out


def group(label, records):
    return SimpleNamespace(cond=SimpleNamespace(label=label), selected=lambda: (records, True))


def result(tmp_path, monkeypatch, learning, random, ablation=None):
    monkeypatch.setattr(fig3, "results_root", lambda: tmp_path)
    if ablation:
        (tmp_path / "fig3").mkdir()
        (tmp_path / "fig3" / "ablation.json").write_text(json.dumps(ablation))
    sweep = SimpleNamespace(tag="fig3", conditions=[SimpleNamespace(
        iterations=1000, experiment_doc={"period": 7.0, "events": EVENTS})])
    objs = [group("learning", learning), group("random", random)]
    return {"metrics": fig3.metrics([], objs, sweep), "groups": [], "sweep": "fig3", "quick": False}


# Learning: 0.016 m/s, a drop to 0.008 for 10 iterations after the
# reconfiguration (from 251) and after the fault, none on reactivation.
LEARNING = [(0, 250, 0.016), (250, 251, 0.008), (251, 261, 0.008), (261, 500, 0.016), (500, 510, 0.008),
            (510, 750, 0.016), (750, 1000, 0.016)]


def test_the_transients_are_paired_differences_with_intervals(tmp_path, monkeypatch):
    res = result(tmp_path, monkeypatch, trials(LEARNING), trials([(0, 1000, 0.004)], seed=1))
    eff = {e["event"]: e for e in res["metrics"]["effects"]}
    assert list(eff) == ["reconfiguration", "fault", "reactivation"]
    assert eff["reconfiguration"]["after_from"] == 251 and eff["fault"]["after_from"] == 500
    rc = eff["reconfiguration"]["learning"]
    assert rc["n"] == 10 and rc["before_cms"]["mean"] == pytest.approx(1.6, abs=0.03)
    assert rc["d5_cms"]["mean"] == pytest.approx(-0.8, abs=0.03)
    assert rc["d10_cms"]["mean"] == pytest.approx(-0.8, abs=0.03)
    assert rc["d5_cms"]["lo"] < rc["d5_cms"]["mean"] < rc["d5_cms"]["hi"] < 0
    assert rc["recovery_cms"]["mean"] == pytest.approx(0.8, abs=0.03)
    assert eff["reactivation"]["learning"]["d5_cms"]["mean"] == pytest.approx(0, abs=0.03)


def test_the_verdicts_follow_the_rule(tmp_path, monkeypatch):
    res = result(tmp_path, monkeypatch, trials(LEARNING), trials([(0, 1000, 0.004)], seed=1))
    v = {c["quantity"]: c["verdict"] for c in fig3.comparisons(res)}
    assert v["Fig. 3: velocity drops after the reconfiguration (iteration 250)"] == "agrees"
    assert v["Fig. 3: velocity drops after the fault (iteration 500)"] == "agrees"
    assert v["Fig. 3: velocity does not drop after the reactivation (iteration 750)"] == "agrees"
    assert v["Fig. 3: learning regains velocity after the fault"] == "agrees"
    # After the reactivation nothing changes: the claimed rise cannot be told.
    assert v["Fig. 3: learning regains velocity after the reactivation"] == "cannot tell"
    assert all(v[f"Fig. 3: learning above random movement, end of the {p} phase"] == "agrees"
               for p in fig3.PHASES)


def test_a_fault_that_costs_nothing_is_not_a_drop(tmp_path, monkeypatch):
    flat = [(0, 1000, 0.016)]
    res = result(tmp_path, monkeypatch, trials(flat, noise=0.003), trials(flat, noise=0.003, seed=1))
    v = {c["quantity"]: c["verdict"] for c in fig3.comparisons(res)}
    assert v["Fig. 3: velocity drops after the fault (iteration 500)"] == "cannot tell"
    assert v["Fig. 3: learning above random movement, end of the fault phase"] == "cannot tell"


def test_the_ablation_table_gives_the_loss_with_intervals(tmp_path, monkeypatch):
    gaits = [{"seed": s, "actions": "12112200", "learning_last20_mps": 0.017, "frozen_mps": 0.02 + 0.001 * s,
              "held_mps": {m: {"90": (0.01 if m == "x3" else 0.02 + 0.001 * s), "0": 0.02 + 0.001 * s}
                           for m in ("x3", "y3")}} for s in range(1, 5)]
    ab = {"command": "tools/reconf/ablation.py results/fig3/ablation.json", "sequence": "s.yaml",
          "profile": "ussr-asran", "fault": {"module": "y3", "angle_deg": 90}, "learn_iterations": 500,
          "warmup": 2, "iterations": 20, "angles_deg": ["90", "0"], "modules": ["x3", "y3"], "gaits": gaits}
    res = result(tmp_path, monkeypatch, trials(LEARNING), trials([(0, 1000, 0.004)], seed=1), ab)
    rows = {(r["module"], r["angle_deg"]): r for r in res["metrics"]["ablation"]["rows"]}
    assert rows[("x3", "90")]["loss_cms"]["mean"] == pytest.approx(1.25)
    assert rows[("x3", "90")]["loss_share"]["mean"] == pytest.approx(1.25 / 2.25, abs=1e-4)
    assert rows[("y3", "90")]["loss_cms"]["mean"] == pytest.approx(0)
    text = "\n".join(fig3.table(res))
    x3 = next(line for line in text.splitlines() if line.startswith("| x3 |"))
    y3 = next(line for line in text.splitlines() if line.startswith("| y3 |"))
    assert "+1.25 [" in x3 and "**" not in x3
    assert y3.endswith("| **+0.00 [+0.00, +0.00] (+0% [+0%, +0%])** |")  # the experiment's fault, bold
