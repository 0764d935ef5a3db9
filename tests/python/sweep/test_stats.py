"""The statistics of the comparisons with the paper (tools/sweep/stats.py)
on data with known answers: fixed seeds, stated tolerances."""
from __future__ import annotations


import numpy as np
import pytest

from sweep import stats


def test_poisson_interval_covers_a_known_rate_about_95_percent_of_the_time():
    """A Poisson process of rate 0.8 per hour watched for 10 h, 2000 times:
    the exact interval holds the rate in at least 95 % of the runs (exact
    intervals are conservative) and not much more (<= 98.5 %)."""
    rng = np.random.default_rng(7)
    rate, hours = 0.8, 10.0
    hits = 0
    for _ in range(2000):
        events = int((np.cumsum(rng.exponential(1 / rate, 40)) < hours).sum())
        r = stats.poisson_rate(events, hours)
        hits += r["lo"] <= rate <= r["hi"]
    assert 0.95 <= hits / 2000 <= 0.985
    assert stats.poisson_rate(0, 10.0)["lo"] == 0.0, "no event: the interval starts at zero"
    # Known exact bounds (Garwood) for 4 events: [1.0899, 10.2416]
    r = stats.poisson_rate(4, 1.0)
    assert r["lo"] == pytest.approx(1.0899, abs=1e-3) and r["hi"] == pytest.approx(10.2416, abs=1e-3)


def test_kaplan_meier_median_of_censored_exponential_samples():
    """Exponential times of median 1000 s (scale 1000 / ln 2), censored at
    a trial end of 2000 s: the KM median is within 15 % of 1000 s on 400
    samples, and its interval holds 1000."""
    rng = np.random.default_rng(3)
    t = rng.exponential(1000 / np.log(2), 400)
    observed = t < 2000
    m = stats.km_median(np.minimum(t, 2000), observed)
    assert m["censored"] == (~observed).sum() > 0
    assert m["median"] == pytest.approx(1000, rel=0.15) and m["lo"] <= 1000 <= m["hi"]
    # More than half censored: the median is not reached, and says so.
    never = stats.km_median([5000] * 6 + [100, 200, 300, 400], [False] * 6 + [True] * 4)
    assert never["median"] is None and never["hi"] is None


def test_bootstrap_fit_recovers_a_known_slope():
    """time = 52 * size + 182 + noise (sd 100 s), 10 trials at each of 6
    sizes: the slope's interval holds 52 and is narrower than 20 s/module;
    with no noise it is exactly the line."""
    rng = np.random.default_rng(11)
    sizes = {m: [(52 * m + 182 + rng.normal(0, 100), True) for _ in range(10)] for m in (10, 20, 30, 40, 50, 60)}
    f = stats.bootstrap_fit(sizes, n_boot=500, seed=1)
    assert f["slope"]["lo"] <= 52 <= f["slope"]["hi"] and f["slope"]["hi"] - f["slope"]["lo"] < 20
    assert f["offset"]["lo"] <= 182 <= f["offset"]["hi"]
    exact = {m: [(52.0 * m + 182, True)] * 3 for m in (10, 20, 30)}
    for by in ("trials", "medians"):
        g = stats.bootstrap_fit(exact, by=by, n_boot=50)
        assert g["slope"]["est"] == pytest.approx(52) and g["slope"]["lo"] == pytest.approx(52)
        assert g["offset"]["est"] == pytest.approx(182)
    assert stats.bootstrap_fit({10: [(1.0, True)]}) is None, "one size: no line"


def test_proportions_wilson_fisher_and_the_papers_counts():
    w = stats.wilson(5, 15)  # known Wilson bounds: 0.1518, 0.5829
    assert (w["lo"], w["hi"]) == (pytest.approx(0.1518, abs=1e-3), pytest.approx(0.5829, abs=1e-3))
    assert stats.wilson(0, 10)["lo"] == 0.0
    assert stats.fisher(5, 15, 3, 13) == pytest.approx(0.686, abs=1e-3)
    assert stats.fisher(10, 10, 0, 10) < 1e-4
    # 23 % and 47 % of trials fell with 10 completed: 3 of 13, 9 of 19; 8 % has no exact count.
    assert [stats.counts_from_percent(p, 10)[k] for p in (23, 47) for k in ("k", "n")] == [3, 13, 9, 19]
    c = stats.counts_from_percent(8, 10)
    assert (c["k"], c["n"], c["exact"]) == (1, 11, False)


def test_mean_and_difference_intervals():
    m = stats.mean_ci([1.0, 2.0, 3.0, 4.0])  # t(0.975, 3) = 3.1824, sd 1.291
    assert m["lo"] == pytest.approx(2.5 - 3.1824 * 1.291 / 2, abs=1e-3)
    assert stats.mean_ci([1.0])["lo"] is None
    d = stats.diff_ci([1, 2, 3], [2, 3, 4.5], paired=True)  # differences 1, 1, 1.5
    assert d["mean"] == pytest.approx(7 / 6) and d["lo"] < 7 / 6 < d["hi"]
    w = stats.diff_ci([1.0, 2.0, 3.0], [11.0, 12.0, 13.0])
    assert w["mean"] == 10 and w["lo"] > 7


def test_samples_without_spread_have_no_difference_interval_and_no_warning():
    """Two QUICK trials with the same time to 90 %: Welch's interval is
    undefined, scipy warns; the difference is given without an interval."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        d = stats.diff_ci([42.0, 42.0], [49.0, 49.0])
    assert d == {"mean": 7.0, "lo": None, "hi": None, "n": 4}


@pytest.mark.parametrize("paper,lo,hi,effect,expected", [
    (52, 30, 66, None, "agrees"),          # inside, width 36 < 52
    (182, -193, 994, None, "cannot tell"),  # inside, width 1187 > 182
    (182, 300, 420, None, "differs"),      # outside
    (0.47, 0.08, 0.58, 0.2, "cannot tell"),
    (0.47, 0.40, 0.55, 0.2, "agrees"),
    (1.0, None, None, None, "cannot tell"),  # no interval: no verdict
])
def test_the_verdict_rule(paper, lo, hi, effect, expected):
    assert stats.verdict(paper, lo, hi, effect) == expected


def test_shape_claims_are_judged_on_the_difference_of_two_windows():
    assert stats.sign_verdict(-0.5, -0.1, "drop") == "agrees"
    assert stats.sign_verdict(0.1, 0.5, "drop") == "differs"
    assert stats.sign_verdict(-0.1, 0.05, "drop") == "cannot tell"  # 0.97 -> 0.95 cm/s inside the noise
    assert stats.sign_verdict(-0.05, 0.04, "none", effect=0.2) == "agrees"
    assert stats.sign_verdict(-0.3, 0.04, "none", effect=0.2) == "cannot tell"
    row = stats.comparison("drop", 0, -0.02, -0.1, 0.05, claim="drop", paper_text="yes")
    assert row["verdict"] == "cannot tell" and row["lo"] == -0.1 and row["paper_text"] == "yes"


def test_the_fast_kaplan_meier_median_is_lifelines_median():
    """km_median_point (used inside the bootstrap) equals lifelines' median
    on random censored samples with ties."""
    rng = np.random.default_rng(5)
    for _ in range(30):
        n = int(rng.integers(3, 15))
        d = rng.integers(1, 8, n).astype(float)
        e = rng.random(n) < 0.6
        assert stats.km_median_point(d, e) == stats.km_median(d, e)["median"]
