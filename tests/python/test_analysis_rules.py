"""The sweep analysis's rules at their boundaries, with expectations written
from their definitions (tools/sweep/analysis.py's docstring, results/REPORT.md),
not from the code's output: the verdict rule (a difference counts when it is
more than 2 standard errors of the difference), the final velocity (mean of
the last 10 % of iterations), convergence (c(k) >= 0.85), divergence (below
0.5 after convergence, re-armed at 0.85) and the time to 90 %.
Part of `make mutate`'s Python campaign (tools/mutate/README.md)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT  # noqa: F401  (puts tools/ on sys.path)
from sweep import analysis  # noqa: E402


def stats(mean, std, n):
    return {"mean": mean, "std": std, "n": n}


# se = sqrt(0.3^2/9 + 0.4^2/16) = sqrt(0.01 + 0.01) = 0.141421...; 2 se = 0.282843
SE2 = 2 * math.sqrt(0.02)


@pytest.mark.parametrize("d, expected", [
    (SE2 * 0.999, "no clear difference"),
    (SE2 * 0.5, "no clear difference"),
    (SE2 * 1.001, "better"),
    (-SE2 * 1.001, "worse"),
    (-SE2 * 0.999, "no clear difference"),
    (0.0, "no clear difference"),
])
def test_verdict_is_two_standard_errors_of_the_difference(d, expected):
    a, b = stats(1.0 + d, 0.3, 9), stats(1.0, 0.4, 16)
    assert analysis._verdict(a, b) == expected


def test_verdict_exactly_at_two_standard_errors_is_no_clear_difference():
    # 0.3^2/1 ... chosen so that 2 se is exact in binary: se = 0.5, 2 se = 1.0
    a, b = stats(2.0, 0.5, 2), stats(1.0, 0.5, 2)     # se = sqrt(0.125 + 0.125) = 0.5
    assert analysis._verdict(a, b) == "no clear difference"
    a = stats(2.0 + 1e-9, 0.5, 2)
    assert analysis._verdict(a, b) == "better"


def test_verdict_lower_is_better_turns_the_words():
    a, b = stats(0.0, 0.1, 10), stats(1.0, 0.1, 10)
    assert analysis._verdict(a, b, higher_better=False) == "better"
    assert analysis._verdict(b, a, higher_better=False) == "worse"
    assert analysis._verdict(a, b) == "worse"


def test_verdict_needs_two_trials_a_side():
    b = stats(1.0, 0.1, 5)
    assert analysis._verdict(stats(None, None, 0), b) == "no completed trial"
    assert analysis._verdict(b, stats(None, None, 0)) == "no completed trial"
    assert analysis._verdict(stats(9.0, 0.0, 1), b) == "not enough trials"
    assert analysis._verdict(b, stats(9.0, 0.0, 1)) == "not enough trials"
    assert analysis._verdict(stats(9.0, 0.1, 2), b) == "better"
    assert analysis._verdict(stats(None, None, 3), b) == "not enough trials"


def test_fall_rate_is_a_bernoulli_mean():
    r = analysis._fall_rate({"fell": 1, "trials": 4})
    assert r == {"mean": 0.25, "std": pytest.approx(math.sqrt(0.25 * 0.75)), "n": 4}
    assert analysis._fall_rate({"fell": 0, "trials": 0}) == {"mean": None, "std": None, "n": 0}


def test_final_velocity_is_the_mean_of_the_last_tenth_in_cm():
    v = [0.0] * 18 + [0.01, 0.03]            # 20 iterations: the last 2
    assert analysis.final_velocity(v) == pytest.approx(2.0)
    assert analysis.final_velocity([0.05] * 3 + [0.02]) == pytest.approx(2.0)   # at least one
    assert analysis.final_velocity([]) is None


def test_window_gives_at_most_about_100_points():
    assert [analysis.window_of(n) for n in (1, 100, 101, 200, 250)] == [1, 1, 2, 2, 3]


def test_convergence_is_the_first_iteration_at_85_percent():
    assert analysis.converged_at(np.array([0.5, 0.84, 0.85, 0.9])) == 2
    assert analysis.converged_at(np.array([0.5, 0.84])) is None
    assert analysis.converged_at(np.array([0.86])) == 0


def test_divergence_counts_falls_below_half_after_convergence_once_per_fall():
    c = np.array([0.2, 0.85, 0.5, 0.49, 0.3, 0.84, 0.2, 0.85, 0.1])
    # armed at 0.85, fell at 0.49 (0.5 is not below half), not re-armed by 0.84,
    # re-armed at the second 0.85, fell again at 0.1
    assert analysis.divergences(c) == 2
    assert analysis.divergences(np.array([0.4, 0.1, 0.9])) == 0


def test_time_to_90_is_the_end_of_the_first_window_reaching_it():
    v = [0.0, 0.0, 0.0089, 0.0091, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]  # final: 1.0 cm/s
    assert analysis.time_to_90(v, 7.0, 10) == pytest.approx(4 * 7.0)   # 0.91 cm/s at the 4th
    assert analysis.time_to_90([0.0, -0.01], 7.0, 2) is None          # final -1 cm/s
    assert analysis.time_to_90([0.0, -0.005], 7.0, 2) is None         # final -0.5 cm/s
    assert analysis.time_to_90([0.01, 0.0], 7.0, 2) is None           # final 0: not positive
    w = [0.0] * 100 + [0.01] * 100                                     # windows of 2
    assert analysis.time_to_90(w, 7.0, 200) == pytest.approx(102 * 7.0)
