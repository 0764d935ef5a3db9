"""Statistical test of learning: N AtronBasic FMU instances on the synthetic
millipede (tools/synthetic_millipede.py), fixed seeds.

Claims, for N = 4..36 legs in steps of 4, 10 trials each:
  - at least 9 of 10 learning trials converge (85 % of legs contributing,
    sustained) within budget(N) = 150 + 70 N iterations;
  - the random policy never converges;
  - the mean convergence time grows about linearly with N: a least-squares
    line explains at least 80 % of its variance (R^2 >= 0.8).
The learning trials end at their convergence (run_trial's until_converged,
checked against whole trials below); the random ones run their budget."""
from __future__ import annotations

import numpy as np
import pytest

import synthetic_millipede as sm
from helpers import fmu_path

LEGS = list(range(4, 37, 4))


@pytest.fixture(scope="module")
def sweeps():
    path = str(fmu_path("atron_basic"))
    return sm.sweep(path, LEGS, 10, "paper", until_converged=True), sm.sweep(path, LEGS, 10, "random")


def test_a_trial_ended_at_its_convergence_is_the_whole_trial_up_to_there():
    whole = sm.sweep(str(fmu_path("atron_basic")), [8], 3, "paper")
    cut = sm.sweep(str(fmu_path("atron_basic")), [8], 3, "paper", until_converged=True)
    for w, c in zip(whole, cut):
        assert w["converged_at"] is not None and c["converged_at"] == w["converged_at"]
        assert len(c["fractions"]) == w["converged_at"] + sm.SUSTAIN
        assert c["fractions"] == w["fractions"][:len(c["fractions"])]


def test_learning_converges_within_budget(sweeps):
    learned, _ = sweeps
    for row in sm.summarise(learned)["rows"]:
        assert row["converged"] >= 9, f"{row['n_legs']} legs: only {row['converged']}/10 within {row['budget']}"


def test_random_policy_never_converges(sweeps):
    _, random = sweeps
    assert all(r["converged_at"] is None for r in random)


def test_convergence_time_grows_about_linearly(sweeps):
    learned, _ = sweeps
    rows = sm.summarise(learned)["rows"]
    x = np.array([r["n_legs"] for r in rows], float)
    y = np.array([r["mean_iterations"] * sm.T for r in rows])
    slope, intercept = sm.fit_line(x, y)
    r2 = 1 - np.sum((y - (slope * x + intercept)) ** 2) / np.sum((y - y.mean()) ** 2)
    print(f"fit: convergence time = {slope:.1f} s per leg + {intercept:.0f} s, R^2 = {r2:.3f}")
    assert slope > 0 and r2 >= 0.8
