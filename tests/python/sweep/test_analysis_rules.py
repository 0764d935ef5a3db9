"""The sweep's rules at their boundaries, with expectations written from
their definitions (tools/sweep/stats.py's RULE and docstring, records.py,
experiments/fig4.py, results/REPORT.md), not from the code's output: the
verdict against the paper (agrees inside an interval no wider than the
effect, cannot tell when wider, differs outside), the shape-claim verdict,
the Welch and Fisher rule among our own conditions (VERSUS_RULE), the final velocity
(mean of the last 10 % of iterations), convergence (c(k) >= 0.85),
divergence (below 0.5 after convergence, re-armed at 0.85) and the time to
90 %.  Part of `make mutate`'s Python campaign (tools/mutate/README.md)."""
from __future__ import annotations


import numpy as np
import pytest
from scipy import stats as st

from sweep import records, stats
from sweep.experiments import fig4


def ms(mean, std, n):
    return {"mean": mean, "std": std, "n": n}


# Equal n and sd: Welch's df is 2 (n - 1), the pooled t test's. n 2, sd 0.5:
# se = sqrt(0.125 + 0.125) = 0.5, df 2, t(0.975, 2) = 4.302653 (the t table),
# so the interval's half-width is 2.151326.
HALF_N2 = 4.302653 * 0.5


@pytest.mark.parametrize("d, expected", [
    (HALF_N2 * 0.999, "no clear difference"),
    (2.0, "no clear difference"),      # beyond 2 se (1.0): the rule is t, not 2 se
    (HALF_N2 * 1.001, "better"),
    (-HALF_N2 * 1.001, "worse"),
    (-HALF_N2 * 0.999, "no clear difference"),
    (0.0, "no clear difference"),
])
def test_verdict_is_the_welch_interval_of_the_difference(d, expected):
    assert stats.versus(ms(1.0 + d, 0.5, 2), ms(1.0, 0.5, 2)) == expected


@pytest.mark.parametrize("seed", range(40))
def test_verdict_agrees_with_welchs_test(seed):
    # an interval excludes zero exactly when the two-sided test's p < 0.05
    rng = np.random.default_rng(seed)
    na, nb = rng.integers(2, 12, size=2)
    sa, sb = rng.uniform(0.05, 1.0, size=2)
    a, b = ms(rng.normal(0, 0.6), sa, int(na)), ms(0.0, sb, int(nb))
    p = st.ttest_ind_from_stats(a["mean"], sa, na, 0.0, sb, nb, equal_var=False).pvalue
    if abs(p - 0.05) < 1e-9:
        pytest.skip("on the boundary")
    assert (stats.versus(a, b) != "no clear difference") == (p < 0.05)


def test_verdict_without_spread_is_the_sign_of_the_difference():
    assert stats.versus(ms(2.0, 0.0, 3), ms(1.0, 0.0, 3)) == "better"
    assert stats.versus(ms(1.0, 0.0, 3), ms(1.0, 0.0, 3)) == "no clear difference"


def test_verdict_takes_numpy_means():
    # a group's numbers may come straight from numpy (np.mean, np.std)
    a, b = ms(np.float64(2.0), np.float64(0.1), 5), ms(np.float64(1.0), np.float64(0.1), 5)
    assert stats.versus(a, b) == "better"
    assert stats.versus(b, a) == "worse"
    assert stats.versus(a, b, higher_better=False) == "worse"


def test_verdict_lower_is_better_turns_the_words():
    a, b = ms(0.0, 0.1, 10), ms(1.0, 0.1, 10)
    assert stats.versus(a, b, higher_better=False) == "better"
    assert stats.versus(b, a, higher_better=False) == "worse"
    assert stats.versus(a, b) == "worse"


def test_verdict_needs_two_trials_a_side():
    b = ms(1.0, 0.1, 5)
    assert stats.versus(ms(None, None, 0), b) == "no completed trial"
    assert stats.versus(b, ms(None, None, 0)) == "no completed trial"
    assert stats.versus(ms(9.0, 0.0, 1), b) == "not enough trials"
    assert stats.versus(b, ms(9.0, 0.0, 1)) == "not enough trials"
    assert stats.versus(ms(9.0, 0.1, 2), b) == "better"
    assert stats.versus(ms(None, None, 3), b) == "not enough trials"


def falls(fell, trials):
    return {"fell": fell, "trials": trials}


def test_fall_counts_are_judged_by_fishers_exact_test():
    # 0 of 10 against 8 of 10: two-sided p = 0.00071 (hypergeometric tails)
    assert stats.versus_falls(falls(0, 10), falls(8, 10)) == "better"
    assert stats.versus_falls(falls(8, 10), falls(0, 10)) == "worse"
    # 1 of 10 against 5 of 10: p = 0.141 > 0.05, though 2 standard errors of a Bernoulli mean would call it
    assert stats.versus_falls(falls(1, 10), falls(5, 10)) == "no clear difference"
    assert stats.versus_falls(falls(0, 10), falls(0, 10)) == "no clear difference"
    assert stats.versus_falls(falls(0, 0), falls(2, 10)) == "no completed trial"
    # the shares are compared, not the counts: 2 of 20 (10 %) against 12 of 20 (60 %), p = 0.0022
    assert stats.versus_falls(falls(2, 20), falls(12, 20)) == "better"
    assert stats.versus_falls(falls(12, 20), falls(2, 20)) == "worse"


def test_final_velocity_is_the_mean_of_the_last_tenth_in_cm():
    v = [0.0] * 18 + [0.01, 0.03]            # 20 iterations: the last 2
    assert records.final_velocity(v) == pytest.approx(2.0)
    assert records.final_velocity([0.05] * 3 + [0.02]) == pytest.approx(2.0)   # at least one
    assert records.final_velocity([]) is None


def test_window_gives_at_most_about_100_points():
    assert [records.window_of(n) for n in (1, 100, 101, 200, 250)] == [1, 1, 2, 2, 3]


def test_convergence_is_the_first_iteration_at_85_percent():
    assert fig4.converged_at(np.array([0.5, 0.84, 0.85, 0.9])) == 2
    assert fig4.converged_at(np.array([0.5, 0.84])) is None
    assert fig4.converged_at(np.array([0.86])) == 0


def test_divergence_counts_falls_below_half_after_convergence_once_per_fall():
    c = np.array([0.2, 0.85, 0.5, 0.49, 0.3, 0.84, 0.2, 0.85, 0.1])
    # armed at 0.85, fell at 0.49 (0.5 is not below half), not re-armed by 0.84,
    # re-armed at the second 0.85, fell again at 0.1
    assert fig4.divergences(c) == 2
    assert fig4.divergences(np.array([0.4, 0.1, 0.9])) == 0
    # staying converged, or dropping but not below half, is no divergence
    assert fig4.divergences(np.array([0.85, 0.9, 0.7, 0.6, 0.95, 0.5])) == 0


def test_time_to_90_is_the_end_of_the_first_window_reaching_it():
    v = [0.0, 0.0, 0.0089, 0.0091, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]  # final: 1.0 cm/s
    assert records.time_to_90(v, 7.0, 10) == pytest.approx(4 * 7.0)   # 0.91 cm/s at the 4th
    assert records.time_to_90([0.0, -0.01], 7.0, 2) is None          # final -1 cm/s
    assert records.time_to_90([0.0, -0.005], 7.0, 2) is None         # final -0.5 cm/s
    assert records.time_to_90([0.01, 0.0], 7.0, 2) is None           # final 0: not positive
    w = [0.0] * 100 + [0.01] * 100                                     # windows of 2
    assert records.time_to_90(w, 7.0, 200) == pytest.approx(102 * 7.0)


@pytest.mark.parametrize("paper, lo, hi, effect, expected", [
    (1.0, 0.9, 1.1, None, "agrees"),          # inside, 0.2 wide against an effect of 1.0
    (1.0, 1.0, 1.5, None, "agrees"),          # on the lower bound is inside
    (1.0, 0.5, 1.0, None, "agrees"),          # on the upper bound is inside
    (1.0, 0.25, 1.25, None, "agrees"),        # exactly as wide as the effect (1.0): not wider
    (1.0, 0.25, 1.2500001, None, "cannot tell"),
    (1.0, 1.0000001, 1.5, None, "differs"),
    (1.0, 0.5, 0.9999999, None, "differs"),
    (-2.0, -3.0, -1.5, None, "agrees"),       # the effect is |paper|
    (-2.0, -4.5, -1.5, None, "cannot tell"),
    (1.0, 0.9, 1.1, 0.1, "cannot tell"),      # a stated effect replaces the default
    (1.0, 0.96, 1.04, 0.1, "agrees"),
    (1.0, None, 1.1, None, "cannot tell"),
    (1.0, 0.9, None, None, "cannot tell"),
])
def test_verdict_against_the_paper(paper, lo, hi, effect, expected):
    assert stats.verdict(paper, lo, hi, effect) == expected


@pytest.mark.parametrize("lo, hi, claim, expected", [
    (0.1, 0.5, "rise", "agrees"), (0.1, 0.5, "drop", "differs"),
    (-0.5, -0.1, "drop", "agrees"), (-0.5, -0.1, "rise", "differs"),
    (0.0, 0.5, "rise", "cannot tell"),        # zero inside: no side excluded
    (-0.5, 0.0, "drop", "cannot tell"),
    (-0.1, 0.1, "rise", "cannot tell"),
    (-0.1, 0.1, "none", "agrees"),            # the paper's 0 under the rule, effect given
    (-0.1, 0.1, "none", "agrees"),
    (None, 0.1, "rise", "cannot tell"),
    (0.1, None, "drop", "cannot tell"),
])
def test_sign_verdict_on_a_shape_claim(lo, hi, claim, expected):
    assert stats.sign_verdict(lo, hi, claim, effect=0.5) == expected


def test_a_claimed_absence_is_judged_by_the_effect():
    assert stats.sign_verdict(-0.3, 0.3, "none", effect=0.5) == "cannot tell"   # 0.6 wide
    assert stats.sign_verdict(0.1, 0.3, "none", effect=0.5) == "differs"        # 0 outside


def test_a_comparison_row_carries_its_verdict_and_default_effect():
    row = stats.comparison("v", 2.0, 2.1, 1.5, 2.5, unit="cm/s", n=10)
    assert (row["verdict"], row["effect"], row["paper_text"]) == ("agrees", 2.0, "2")
    row = stats.comparison("drop", 0, -0.4, -0.6, -0.2, claim="drop")
    assert row["verdict"] == "agrees" and row["claim"] == "drop"
