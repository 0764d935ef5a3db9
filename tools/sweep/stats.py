"""Intervals, tests and the one verdict rule for every comparison with the
paper (results/REPORT.md, "How a comparison is judged": RULE below).

All intervals are two-sided 95 % (LEVEL). Every function returns plain
dicts of floats (JSON-ready; None where a bound does not exist, e.g. a
Kaplan-Meier median never reached). API:

    mean_ci(xs)                     -> {"mean", "lo", "hi", "sd", "n"}
        Student t interval of a mean (n >= 2; lo/hi None below).
    diff_ci(a, b, paired=False)     -> {"mean", "lo", "hi", "n"}
        Interval of mean(b) - mean(a): paired (b[i] - a[i], the same trials:
        two windows of one trial) or Welch (two groups of trials).
    wilson(k, n)                    -> {"rate", "lo", "hi", "k", "n"}
        Wilson score interval of a proportion k / n.
    fisher(k1, n1, k2, n2)          -> two-sided p of Fisher's exact test
        (k1 of n1 against k2 of n2).
    counts_from_percent(pct, completed)
                                    -> {"k", "n", "pct_of_counts", "exact"}
        A paper's "pct % of the trials fell, results on `completed` completed
        trials" as counts: the k for which k / (completed + k) is nearest
        pct / 100 (exact when it rounds to pct).
    poisson_rate(events, exposure)  -> {"rate", "lo", "hi", "events", "exposure"}
        Events per unit of exposure with the exact (Garwood, chi-square)
        interval; lo is 0 when there is no event.
    km_median(durations, observed)  -> {"median", "lo", "hi", "n", "events", "censored"}
        Kaplan-Meier median (lifelines) with its interval; a trial with
        observed False is censored at its duration (never converged by the
        end). None where the curve does not reach 0.5.
    km_median_point(durations, observed) -> the median alone, fast (for resampling).
    bootstrap_fit(points, by="trials"|"medians", n_boot, seed)
                                    -> {"slope", "offset", "n", ...} each {"est", "lo", "hi"}
        Least squares time = slope * size + offset over the trials (converged
        ones) or over the per-size Kaplan-Meier medians; percentile bootstrap
        resampling trials within each size (seeded numpy Generator).
    rate_ratio(k1, e1, k2, e2)      -> {"ratio", "lo", "hi"}
        The second Poisson rate over the first, exact conditional interval.
    verdict(paper, lo, hi, effect)  -> "agrees" | "differs" | "cannot tell"
    sign_verdict(lo, hi, claim, effect, null=0)
                                    -> the same for a shape claim ("drop",
        "rise", "none") on the interval of a difference of two windows
        (null 0), or of a ratio (null 1).
    comparison(quantity, paper, est, lo, hi, effect=, unit=, n=, how=, paper_text=, claim=, null=)
                                    -> one comparison row (dict) with its verdict:
        {"quantity", "paper", "paper_text", "est", "lo", "hi", "unit", "n",
         "how", "effect", "claim", "null", "verdict"}. Every experiment's
        comparisons(res) returns a list of these; report.py renders them.

And for comparisons among our own conditions (CPG, links), by VERSUS_RULE
(the text those tables print): versus(a, b, higher_better) on two groups'
{"mean", "std", "n"} (Welch t), versus_falls(a, b) on {"fell", "trials"}
(Fisher's exact test).
"""
from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import stats as st

LEVEL = 0.95

RULE = ("Each comparison with the paper gives the paper's value, ours with its 95 % interval, and a verdict: "
        "**agrees** when the paper's value lies inside our interval and the interval is no wider than the "
        "effect in question; **cannot tell** when it lies inside but the interval is wider than that effect "
        "(the data could not have shown a difference that matters); **differs** when it lies outside. "
        "The effect in question is stated per row; by default it is the paper's value itself (an interval "
        "wider than the number cannot tell it from zero or from twice itself). A shape claim (a drop, a "
        "regain) is the difference of the two windows, trial by trial, with its interval: a claimed drop or "
        "rise agrees when the interval excludes zero on the claimed side, differs when it excludes zero on "
        "the other side, and cannot tell when it contains zero; a claimed absence of a drop is the paper's "
        "value 0 under the rule above. Intervals: means Student t; differences paired t over trials; "
        "proportions Wilson, with Fisher's exact test against the paper's counts; event rates exact Poisson; "
        "convergence times Kaplan-Meier medians (trials that never converge censored at their end); fits "
        "percentile bootstrap, trials resampled within each size.")


def _f(x) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else float(x)


def mean_ci(xs) -> dict:
    xs = np.asarray([x for x in xs if x is not None], float)
    n = len(xs)
    if n == 0:
        return {"mean": None, "lo": None, "hi": None, "sd": None, "n": 0}
    m = float(xs.mean())
    if n < 2:
        return {"mean": m, "lo": None, "hi": None, "sd": None, "n": 1}
    sd = float(xs.std(ddof=1))
    h = st.t.ppf(0.5 + LEVEL / 2, n - 1) * sd / math.sqrt(n)
    return {"mean": m, "lo": m - h, "hi": m + h, "sd": sd, "n": n}


def diff_ci(a, b, paired: bool = False) -> dict:
    """mean(b) - mean(a) with its interval."""
    if paired:
        pairs = [(x, y) for x, y in zip(a, b) if x is not None and y is not None]
        r = mean_ci([y - x for x, y in pairs])
        return {k: r[k] for k in ("mean", "lo", "hi", "n")}
    a = [x for x in a if x is not None]
    b = [x for x in b if x is not None]
    if len(a) < 2 or len(b) < 2:
        m = float(np.mean(b) - np.mean(a)) if a and b else None
        return {"mean": m, "lo": None, "hi": None, "n": len(a) + len(b)}
    m, n = float(np.mean(b) - np.mean(a)), len(a) + len(b)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        ci = st.ttest_ind(b, a, equal_var=False).confidence_interval(LEVEL)
    if caught:  # samples (nearly) without spread: scipy calls its interval unreliable, so none
        return {"mean": m, "lo": None, "hi": None, "n": n}
    return {"mean": m, "lo": _f(ci.low), "hi": _f(ci.high), "n": n}


def wilson(k: int, n: int) -> dict:
    if n == 0:
        return {"rate": None, "lo": None, "hi": None, "k": k, "n": 0}
    ci = st.binomtest(k, n).proportion_ci(LEVEL, method="wilson")
    return {"rate": k / n, "lo": float(ci.low), "hi": float(ci.high), "k": k, "n": n}


def fisher(k1: int, n1: int, k2: int, n2: int) -> float:
    return float(st.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]]).pvalue)


def counts_from_percent(pct: float, completed: int) -> dict:
    best = min(range(0, 10 * completed + 1), key=lambda k: abs(k / (completed + k) - pct / 100))
    share = 100 * best / (completed + best)
    return {"k": best, "n": completed + best, "pct_of_counts": share, "exact": round(share) == round(pct)}


def poisson_rate(events: int, exposure: float) -> dict:
    if exposure <= 0:
        return {"rate": None, "lo": None, "hi": None, "events": events, "exposure": exposure}
    a = 1 - LEVEL
    lo = st.chi2.ppf(a / 2, 2 * events) / 2 if events else 0.0
    hi = st.chi2.ppf(1 - a / 2, 2 * events + 2) / 2
    return {"rate": events / exposure, "lo": float(lo / exposure), "hi": float(hi / exposure),
            "events": events, "exposure": exposure}


def km_median(durations, observed) -> dict:
    from lifelines import KaplanMeierFitter
    from lifelines.utils import median_survival_times
    d = np.asarray(durations, float)
    e = np.asarray(observed, bool)
    out = {"n": int(len(d)), "events": int(e.sum()), "censored": int((~e).sum())}
    if not len(d):
        return {"median": None, "lo": None, "hi": None, **out}
    kmf = KaplanMeierFitter(alpha=1 - LEVEL).fit(d, e)
    ci = median_survival_times(kmf.confidence_interval_).to_numpy()[0]
    return {"median": _f(kmf.median_survival_time_), "lo": _f(ci[0]), "hi": _f(ci[1]), **out}


def _line(x, y) -> tuple[float, float]:
    a, b = np.polyfit(np.asarray(x, float), np.asarray(y, float), 1)
    return float(a), float(b)


def km_median_point(durations, observed) -> float | None:
    """The Kaplan-Meier median alone (the first time the product-limit
    estimate reaches 0.5, as lifelines' median_survival_time_), computed
    directly: the bootstrap needs thousands, lifelines takes ~40 ms a fit.
    tests/python/sweep/test_stats.py checks it equal to lifelines'."""
    d = np.asarray(durations, float)
    e = np.asarray(observed, bool)
    log_s = 0.0  # lifelines' sum of log(n - deaths) - log(n), so ties at 0.5 fall alike
    for t in np.unique(d[e]):
        n = np.count_nonzero(d >= t)
        with np.errstate(divide="ignore"):  # all at risk converge: log 0, S = 0
            log_s += np.log(n - np.count_nonzero(e & (d == t))) - np.log(n)
        if np.exp(log_s) <= 0.5:
            return float(t)
    return None


def _medians(sizes: dict) -> tuple[list, list]:
    xs, ys = [], []
    for size, trials in sorted(sizes.items()):
        m = km_median_point([t for t, _ in trials], [o for _, o in trials])
        if m is not None:
            xs.append(size)
            ys.append(m)
    return xs, ys


def bootstrap_fit(sizes: dict, by: str = "trials", n_boot: int = 2000, seed: int = 1) -> dict | None:
    """sizes: {size: [(time, observed), ...]} (observed False: censored at
    time). by "trials": the converged trials' times; by "medians": the
    per-size Kaplan-Meier medians (sizes whose median is not reached are
    left out of that fit, and counted in `left_out`)."""
    def fit_of(s):
        if by == "trials":
            pts = [(k, t) for k, trials in s.items() for t, o in trials if o]
            x, y = [p[0] for p in pts], [p[1] for p in pts]
        else:
            x, y = _medians(s)
        return _line(x, y) if len(set(x)) >= 2 else None
    est = fit_of(sizes)
    if est is None:
        return None
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        s = {k: [v[i] for i in rng.integers(0, len(v), len(v))] for k, v in sizes.items() if v}
        f = fit_of(s)
        if f is not None:
            boots.append(f)
    boots = np.asarray(boots)
    q = [100 * (1 - LEVEL) / 2, 100 * (1 + LEVEL) / 2]
    (a_lo, a_hi), (b_lo, b_hi) = np.percentile(boots[:, 0], q), np.percentile(boots[:, 1], q)
    out = {"slope": {"est": est[0], "lo": float(a_lo), "hi": float(a_hi)},
           "offset": {"est": est[1], "lo": float(b_lo), "hi": float(b_hi)},
           "by": by, "n_boot": n_boot, "seed": seed, "resamples_used": len(boots),
           "sizes": sorted(sizes)}
    if by == "trials":
        out["n"] = sum(o for v in sizes.values() for _, o in v)
    else:
        used = _medians(sizes)[0]
        out["n"] = len(used)
        out["left_out"] = sorted(set(sizes) - set(used))
    return out


def verdict(paper: float, lo: float | None, hi: float | None, effect: float | None = None) -> str:
    if lo is None or hi is None:
        return "cannot tell"
    if not lo <= paper <= hi:
        return "differs"
    effect = abs(paper) if effect is None else effect
    return "cannot tell" if hi - lo > effect else "agrees"


def sign_verdict(lo: float | None, hi: float | None, claim: str, effect: float | None = None,
                 null: float = 0.0) -> str:
    """claim: "rise" (the difference is claimed > null), "drop" (< null), or
    "none" (claimed = null; judged by verdict with the given effect). null is
    0 for a difference, 1 for a ratio."""
    if lo is None or hi is None:
        return "cannot tell"
    if claim == "none":
        return verdict(null, lo, hi, effect)
    pos, neg = lo > null, hi < null
    if not (pos or neg):
        return "cannot tell"
    return "agrees" if pos == (claim == "rise") else "differs"


def comparison(quantity: str, paper, est, lo, hi, *, effect=None, unit: str = "", n=None, how: str = "",
               paper_text: str | None = None, claim: str | None = None, null: float = 0.0) -> dict:
    """One row of the report's comparisons with the paper. A numeric paper
    value is judged by verdict(); with claim set (shape claims), est/lo/hi
    are the difference of two windows and the row is judged by sign_verdict()."""
    v = sign_verdict(lo, hi, claim, effect, null) if claim else verdict(paper, lo, hi, effect)
    return {"quantity": quantity, "paper": paper, "paper_text": paper_text if paper_text is not None else f"{paper:g}",
            "est": _f(est), "lo": _f(lo), "hi": _f(hi), "unit": unit, "n": n, "how": how,
            "effect": effect if effect is not None or claim else (abs(paper) if isinstance(paper, (int, float)) else None),
            "claim": claim, "null": null if claim else None, "verdict": v}


VERSUS_RULE = ("better or worse when the 95 % Welch t interval of the difference of the means (completed "
               "trials) excludes zero, otherwise no clear difference; fall counts by Fisher's exact test "
               "(p < 0.05)")


def versus(a: dict, b: dict, higher_better: bool = True) -> str:
    """a against b ({"mean", "std", "n"}, two groups of trials) by VERSUS_RULE:
    Welch's t interval, so that a difference of two trials a side needs about
    twice the margin it needs at ten (t with 2 degrees of freedom is 4.30)."""
    if not a["n"] or not b["n"]:
        return "no completed trial"
    if a.get("mean") is None or b.get("mean") is None or a["n"] < 2 or b["n"] < 2:
        return "not enough trials"
    va, vb = a["std"] ** 2 / a["n"], b["std"] ** 2 / b["n"]
    d = a["mean"] - b["mean"]
    half = 0.0
    if va + vb > 0:
        df = (va + vb) ** 2 / (va ** 2 / (a["n"] - 1) + vb ** 2 / (b["n"] - 1))
        half = float(st.t.ppf(0.5 + LEVEL / 2, df)) * math.sqrt(va + vb)
    if abs(d) <= half:
        return "no clear difference"
    return "better" if (d > 0) == higher_better else "worse"


def versus_falls(a: dict, b: dict) -> str:
    """a's falls against b's ({"fell", "trials"}) by VERSUS_RULE: fewer is better."""
    if not a["trials"] or not b["trials"]:
        return "no completed trial"
    if fisher(a["fell"], a["trials"], b["fell"], b["trials"]) >= 1 - LEVEL:
        return "no clear difference"
    return "better" if a["fell"] / a["trials"] < b["fell"] / b["trials"] else "worse"


def rate_ratio(k1: int, e1: float, k2: int, e2: float) -> dict:
    """(k2 / e2) / (k1 / e1), two Poisson rates, with the exact conditional
    interval: given k1 + k2 events, k2 is binomial; its Clopper-Pearson
    interval, as odds, times e1 / e2. None bounds where there is no event."""
    n = k1 + k2
    if n == 0 or e1 <= 0 or e2 <= 0:
        return {"ratio": None, "lo": None, "hi": None}
    ci = st.binomtest(k2, n).proportion_ci(LEVEL, method="exact")
    odds = lambda p: p / (1 - p) * e1 / e2 if p < 1 else None  # noqa: E731
    return {"ratio": (k2 / e2) / (k1 / e1) if k1 else None, "lo": odds(ci.low), "hi": odds(ci.high)}
