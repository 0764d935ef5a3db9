"""Fig. 4 (paper V-B): the millipede with 4 to 36 legs; convergence time
against size, and divergences.

Definitions (also in results/REPORT.md):
- contributing legs: at iteration k, the fraction c(k) of leg modules
  whose greedy action (unique largest Q) turns them the right way for
  their side, for the better of the two walking directions.
- convergence: the first k with c(k) >= 0.85; time k * T.
- divergence: after convergence, c(k) falls below 0.5 (half the legs lost:
  a major drop); one event per fall, counted again only after c(k) has come
  back to >= 0.85."""
from __future__ import annotations

import numpy as np

from .. import plots
from ..plots import plt
from .. import stats
from ..records import mean_std, rnd
from ..text import fmt, ms as ms_text

CONVERGED, DIVERGED = 0.85, 0.5
PAPER_FIT = (52.0, 182.0)             # s per module, s (paper V-B)
FIT_MAX_MODULES = 60                  # the paper's fit interval: 4..24 legs
TREND_WINDOWS = ((10, 30), (40, 60))  # divergence rate: the two halves of the paper's interval
N_BOOT, BOOT_SEED = 2000, 1


def converged_at(c: np.ndarray) -> int | None:
    hit = np.flatnonzero(c >= CONVERGED)
    return int(hit[0]) if len(hit) else None


def divergences(c: np.ndarray) -> int:
    n, armed = 0, False
    for x in c:
        if armed and x < DIVERGED:
            n, armed = n + 1, False
        elif x >= CONVERGED:
            armed = True
    return n


def group_metrics(records: list[dict]) -> dict:
    """Per trial: when it first converged, how often it diverged after, and
    its exposure (hours from first convergence to the end); per group the
    divergence rate per hour of exposure (exact Poisson interval), the
    Kaplan-Meier median convergence time (a trial that never converged is
    censored at its end), and the converged trials' mean (the paper's bars,
    biased to the trials that converged)."""
    per = []
    for r in records:
        if "legs" not in r:  # a failed trial
            continue
        c = np.maximum(r["legs"]["forward"], r["legs"]["backward"])
        k = converged_at(c)
        hours = r["iterations"] * r["period_s"] / 3600
        per.append({"trial": r["trial"], "converged_iteration": k,
                    "converged_s": rnd(k * r["period_s"], 1) if k is not None else None,
                    "end_s": rnd(r["iterations"] * r["period_s"], 1),
                    "divergences": divergences(c), "hours": rnd(hours, 4),
                    "exposure_h": rnd(hours - k * r["period_s"] / 3600, 4) if k is not None else None,
                    "final_contributing": rnd(c[-1], 4)})
    t_mean, t_std = mean_std([p["converged_s"] for p in per])
    exposure = sum(p["exposure_h"] for p in per if p["exposure_h"] is not None)
    events = sum(p["divergences"] for p in per)
    km = stats.km_median([p["converged_s"] if p["converged_s"] is not None else p["end_s"] for p in per],
                         [p["converged_s"] is not None for p in per])
    return {"per_trial": per,
            "converged": sum(p["converged_iteration"] is not None for p in per),
            "convergence_s": {"mean": t_mean, "std": t_std},
            "convergence_km_s": {k: rnd(v, 1) if isinstance(v, float) else v for k, v in km.items()},
            "divergences_per_hour": {k: rnd(v, 4) if isinstance(v, float) else v
                                     for k, v in stats.poisson_rate(events, exposure).items()}}


def fit(points: list[tuple[int, float]]) -> dict | None:
    """Least squares time = a * modules + b over individual trials."""
    if len({m for m, _ in points}) < 2:
        return None
    x, y = np.array([p[0] for p in points], float), np.array([p[1] for p in points], float)
    a, b = np.polyfit(x, y, 1)
    resid = y - (a * x + b)
    r2 = 1 - resid.var() / y.var() if y.var() > 0 else 1.0
    return {"per_module_s": rnd(a, 2), "offset_s": rnd(b, 1), "r2": rnd(r2, 3), "n": len(points),
            "modules": sorted({int(m) for m, _ in points})}


def _sizes(groups, up_to=None) -> dict:
    """{modules: [(time, converged), ...]}: a trial that never converged is
    censored at its end."""
    out = {}
    for g in groups:
        if up_to is None or g["modules"] <= up_to:
            out[g["modules"]] = [(p["converged_s"], True) if p["converged_s"] is not None else (p["end_s"], False)
                                 for p in g["per_trial"]]
    return out


def _divergence_trend(groups) -> dict:
    """The paper's "divergence frequency increases with the number of
    modules" over its interval: the rate at 40-60 modules over the rate at
    10-30 (exact conditional interval)."""
    def pooled(lo, hi):
        gs = [g for g in groups if lo <= g["modules"] <= hi]
        return (sum(g["divergences_per_hour"]["events"] for g in gs),
                sum(g["divergences_per_hour"]["exposure"] for g in gs))
    (k1, e1), (k2, e2) = pooled(*TREND_WINDOWS[0]), pooled(*TREND_WINDOWS[1])
    return {"windows": TREND_WINDOWS, "events": [k1, k2], "exposure_h": [rnd(e1, 3), rnd(e2, 3)],
            **{k: rnd(v, 3) for k, v in stats.rate_ratio(k1, e1, k2, e2).items()}}


def metrics(groups, objs, sweep) -> dict:
    pts_paper, pts_all = [], []
    for g in groups:
        modules = g["modules"]
        for p in g["per_trial"]:
            if p["converged_s"] is not None:
                pts_all.append((modules, p["converged_s"]))
                if modules <= FIT_MAX_MODULES:
                    pts_paper.append((modules, p["converged_s"]))
    boot = {}
    for key, up_to in (("to_60_modules", FIT_MAX_MODULES), ("all", None)):
        for by in ("trials", "medians"):
            f = stats.bootstrap_fit(_sizes(groups, up_to), by=by, n_boot=N_BOOT, seed=BOOT_SEED)
            boot[f"{by}_{key}"] = _rounded(f) if f else None
    return {"fit_to_60_modules": fit(pts_paper), "fit_all": fit(pts_all), "bootstrap_fits": boot,
            "divergence_trend": _divergence_trend(groups) if groups else None,
            "paper_fit": {"per_module_s": PAPER_FIT[0], "offset_s": PAPER_FIT[1]},
            "definitions": {"converged_fraction": CONVERGED, "diverged_fraction": DIVERGED}}


def _rounded(f: dict) -> dict:
    return {k: ({kk: rnd(vv, 2) for kk, vv in v.items()} if isinstance(v, dict) else v) for k, v in f.items()}


def comparisons(res) -> list[dict]:
    """The paper's Fig. 4 numbers against ours, each judged by stats.verdict."""
    m, out = res["metrics"], []
    for key, text in (("trials_to_60_modules", "over the converged trials, 10-60 modules"),
                      ("medians_to_60_modules", "over the Kaplan-Meier medians, 10-60 modules")):
        f = m["bootstrap_fits"].get(key)
        if not f:
            continue
        how = f"bootstrap 95 % (n_boot {f['n_boot']}, trials resampled within each size), {f['n']} " + \
            ("trials" if f["by"] == "trials" else "sizes")
        for part, paper, unit in (("slope", PAPER_FIT[0], "s/module"), ("offset", PAPER_FIT[1], "s")):
            out.append(stats.comparison(f"Fig. 4(a): convergence time {'per module' if part == 'slope' else 'offset'}, "
                                        f"fit {text}", paper, f[part]["est"], f[part]["lo"], f[part]["hi"],
                                        unit=unit, n=f["n"], how=how))
    t = m.get("divergence_trend")
    if t and t["lo"] is not None:
        (a, b), (c, d) = t["windows"]
        out.append(stats.comparison(
            f"Fig. 4(b): divergences per hour rise with size (rate at {c}-{d} over the rate at {a}-{b} modules)",
            1, t["ratio"], t["lo"], t["hi"], claim="rise", null=1.0, paper_text="rises (ratio > 1)", n=sum(t["events"]),
            how=f"exact conditional interval of two Poisson rates; {t['events'][0]} and {t['events'][1]} divergences "
                f"in {t['exposure_h'][0]:.1f} and {t['exposure_h'][1]:.1f} h after first convergence"))
    return out


def table(res):
    m = res["metrics"]
    a, b = PAPER_FIT
    rows = ["| quantity | paper | measured | difference |", "|---|---|---|---|"]
    for key, text in (("fit_to_60_modules", "10-60 modules (the paper's interval)"), ("fit_all", "all sizes")):
        f = m[key]
        if f:
            rows.append(f"| convergence time per module, least squares over the converged trials, {text}, s | {a:g} | "
                        f"{f['per_module_s']:.1f} (R^2 {f['r2']:.2f}, {f['n']} trials) | {f['per_module_s'] - a:+.1f} |")
            rows.append(f"| convergence time offset, same fit, {text}, s | {b:g} | {f['offset_s']:.0f} | "
                        f"{f['offset_s'] - b:+.0f} |")
        else:
            rows.append(f"| fit over {text} | {a:g} s/module + {b:g} s | not enough converged sizes | - |")
    rows += ["", "Bootstrap fits (95 % percentile intervals; trials resampled within each size, "
             f"{N_BOOT} resamples, seed {BOOT_SEED}; over the medians, a size whose median is not reached "
             "drops out of that resample's fit):", "",
             "| fit | sizes | slope, s/module | offset, s |", "|---|---|---|---|"]
    for key in ("trials_to_60_modules", "trials_all", "medians_to_60_modules", "medians_all"):
        f = (m.get("bootstrap_fits") or {}).get(key)
        if f:
            over = "converged trials" if f["by"] == "trials" else "Kaplan-Meier medians"
            rows.append(f"| {over} | {min(f['sizes'])}-{max(f['sizes'])} modules | {_ci(f['slope'], 1)} | "
                        f"{_ci(f['offset'], 0)} |")
    rows += ["", "Per size. Convergence: Kaplan-Meier median (a trial that never converged is censored at its "
             "end, 7210 s) with its 95 % interval, and the mean +- sd of the converged trials only (the paper's "
             "bars; biased low where trials never converged). Divergences per hour of exposure: the hours "
             "after each trial's first convergence, summed over the size's trials, exact Poisson 95 % interval.", "",
             "| legs | modules | trials | converged | KM median convergence, s (95 %) | converged trials' mean, s | "
             "paper fit, s | divergences / exposure h | divergences per hour (95 %) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for g in sorted(res["groups"], key=lambda g: g["modules"]):
        km, d = g.get("convergence_km_s") or {}, g["divergences_per_hour"]
        rows.append(f"| {g['legs']} | {g['modules']} | {g['trials_done']} | {g['converged']} | "
                    f"{_km(km)} | {ms_text(g['convergence_s'], 0)} | {a * g['modules'] + b:g} | "
                    f"{d.get('events', '-')} / {fmt(d.get('exposure'), 1)} | {_rate(d)} |")
    return rows


def _ci(d, nd):
    return f"{d['est']:.{nd}f} [{d['lo']:.{nd}f}, {d['hi']:.{nd}f}]"


def _km(km):
    if km.get("median") is None:
        return f"not reached ({km.get('censored', '-')} censored)"
    hi = "not reached" if km.get("hi") is None else f"{km['hi']:.0f}"
    lo = "-" if km.get("lo") is None else f"{km['lo']:.0f}"
    return f"{km['median']:.0f} [{lo}, {hi}]" + (f", {km['censored']} censored" if km.get("censored") else "")


def _rate(d):
    if d.get("rate") is None:
        return "-"
    return f"{d['rate']:.2f} [{d['lo']:.2f}, {d['hi']:.2f}]"


def rows(res):
    f = res["metrics"]["fit_to_60_modules"] or {}
    yield "fig4.per-module", "Fig. 4: convergence time per module (fit to 60 modules)", f"{PAPER_FIT[0]:g} s", \
        f"{fmt(f.get('per_module_s'), 1)} s"
    yield "fig4.offset", "Fig. 4: convergence time offset", f"{PAPER_FIT[1]:g} s", f"{fmt(f.get('offset_s'), 0)} s"


def _err(centre, lo, hi):
    """Asymmetric error bars that never reach below zero."""
    return [[max(0.0, c - max(0.0, l)) for c, l in zip(centre, lo)], [h - c for c, h in zip(centre, hi)]]


def fig4a(res: dict):
    """Kaplan-Meier median convergence time per size with its interval (an
    open upper bound drawn to the trial end, marked), every trial as a dot,
    censored trials as x at the trial end, n per point; the paper's line
    and the bootstrap fit over the trials."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    gs = sorted(res["groups"], key=lambda g: g["modules"])
    for g in gs:
        done = [p["converged_s"] for p in g["per_trial"] if p["converged_s"] is not None]
        cens = [p["end_s"] for p in g["per_trial"] if p["converged_s"] is None]
        ax.plot([g["modules"] - 1.2] * len(done), done, ".", color="tab:gray", ms=3, alpha=0.6)
        ax.plot([g["modules"] - 1.2] * len(cens), cens, "x", color="tab:red", ms=5)
    have = [g for g in gs if (g.get("convergence_km_s") or {}).get("median") is not None]
    xs = [g["modules"] for g in have]
    med = [g["convergence_km_s"]["median"] for g in have]
    lo = [g["convergence_km_s"]["lo"] or 0.0 for g in have]
    ends = [max(p["end_s"] for p in g["per_trial"]) for g in have]
    hi = [g["convergence_km_s"]["hi"] if g["convergence_km_s"]["hi"] is not None else e for g, e in zip(have, ends)]
    ax.errorbar(xs, med, yerr=_err(med, lo, hi), fmt="o", color="tab:blue", capsize=3,
                label="Kaplan-Meier median, 95 % interval")
    for g, x, y in zip(have, xs, med):
        km = g["convergence_km_s"]
        ax.annotate(f"n={km['n']}" + (f"\n{km['censored']} cens." if km["censored"] else ""), (x, y),
                    xytext=(4, -4), textcoords="offset points", fontsize=6)
        if km["hi"] is None:
            ax.annotate("^ open", (x, ends[xs.index(x)]), xytext=(-8, 2), textcoords="offset points", fontsize=6)
    ax.plot([], [], ".", color="tab:gray", label="a trial's first convergence")
    ax.plot([], [], "x", color="tab:red", label="never converged (censored at the end)")
    m = res["metrics"]
    span = [min([g["modules"] for g in gs] or [10]), max([g["modules"] for g in gs] or [90])]
    p = m["paper_fit"]
    ax.plot(span, [p["per_module_s"] * x + p["offset_s"] for x in span], "k--",
            label=f"paper: {p['per_module_s']:g} s/module + {p['offset_s']:g} s")
    f = (m.get("bootstrap_fits") or {}).get("trials_to_60_modules")
    if f:
        ax.plot(span, [f["slope"]["est"] * x + f["offset"]["est"] for x in span], "tab:red", lw=1,
                label=f"fit here (trials, 10-60): {f['slope']['est']:.0f} [{f['slope']['lo']:.0f}, "
                      f"{f['slope']['hi']:.0f}] s/module + {f['offset']['est']:.0f} s")
    ax.set(xlabel="modules", ylabel="convergence time (s)",
           title=plots.title(res, "Fig. 4(a): convergence time"))
    ax.set_ylim(bottom=0)
    ax.title.set_fontsize(9)
    ax.legend(fontsize=7, loc="upper left")
    return fig


def fig4b(res: dict):
    """Divergences per hour after first convergence, exact Poisson 95 %
    intervals (never below zero), events / exposure hours per point."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    gs = sorted([g for g in res["groups"] if g["divergences_per_hour"].get("rate") is not None],
                key=lambda g: g["modules"])
    xs = [g["modules"] for g in gs]
    d = [g["divergences_per_hour"] for g in gs]
    ax.errorbar(xs, [x["rate"] for x in d], yerr=_err([x["rate"] for x in d], [x["lo"] for x in d],
                                                       [x["hi"] for x in d]),
                fmt="o-", color="tab:blue", capsize=3, label="divergences per hour")
    for x, r in zip(xs, d):
        ax.annotate(f"{r['events']}/{r['exposure']:.0f} h", (x, r["rate"]), xytext=(4, -8),
                    textcoords="offset points", fontsize=6)
    ax.set(xlabel="modules", ylabel="divergences per hour after first convergence",
           title=plots.title(res, "Fig. 4(b): divergence (exact Poisson 95 % intervals)"))
    ax.set_ylim(bottom=0)
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    return fig


FIGURES = {"fig4a": fig4a, "fig4b": fig4b}
