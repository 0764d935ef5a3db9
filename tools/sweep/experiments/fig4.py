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
from ..records import mean_std, rnd
from ..text import fmt, ms as ms_text

CONVERGED, DIVERGED = 0.85, 0.5
PAPER_FIT = (52.0, 182.0)             # s per module, s (paper V-B)
FIT_MAX_MODULES = 60                  # the paper's fit interval: 4..24 legs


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
    """Per trial: when it converged, how often it diverged; and the group's
    means (added to the group's results)."""
    per = []
    for r in records:
        if "legs" not in r:  # a failed trial
            continue
        c = np.maximum(r["legs"]["forward"], r["legs"]["backward"])
        k = converged_at(c)
        hours = r["iterations"] * r["period_s"] / 3600
        per.append({"trial": r["trial"], "converged_iteration": k,
                    "converged_s": rnd(k * r["period_s"], 1) if k is not None else None,
                    "divergences": divergences(c), "hours": rnd(hours, 4),
                    "final_contributing": rnd(c[-1], 4)})
    t_mean, t_std = mean_std([p["converged_s"] for p in per])
    d_mean, d_std = mean_std([p["divergences"] / p["hours"] for p in per if p["hours"]])
    return {"per_trial": per,
            "converged": sum(p["converged_iteration"] is not None for p in per),
            "convergence_s": {"mean": t_mean, "std": t_std},
            "divergences_per_hour": {"mean": d_mean, "std": d_std}}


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


def metrics(groups, objs, sweep) -> dict:
    pts_paper, pts_all = [], []
    for g in groups:
        modules = g["modules"]
        for p in g["per_trial"]:
            if p["converged_s"] is not None:
                pts_all.append((modules, p["converged_s"]))
                if modules <= FIT_MAX_MODULES:
                    pts_paper.append((modules, p["converged_s"]))
    return {"fit_to_60_modules": fit(pts_paper), "fit_all": fit(pts_all),
            "paper_fit": {"per_module_s": PAPER_FIT[0], "offset_s": PAPER_FIT[1]},
            "definitions": {"converged_fraction": CONVERGED, "diverged_fraction": DIVERGED}}


def table(res):
    m = res["metrics"]
    a, b = PAPER_FIT
    rows = ["| quantity | paper | measured | difference |", "|---|---|---|---|"]
    for key, text in (("fit_to_60_modules", "10-60 modules (the paper's interval)"), ("fit_all", "all sizes")):
        f = m[key]
        if f:
            rows.append(f"| convergence time per module, fit over {text}, s | {a:g} | {f['per_module_s']:.1f} "
                        f"(R^2 {f['r2']:.2f}, {f['n']} trials) | {f['per_module_s'] - a:+.1f} |")
            rows.append(f"| convergence time offset, fit over {text}, s | {b:g} | {f['offset_s']:.0f} | {f['offset_s'] - b:+.0f} |")
        else:
            rows.append(f"| fit over {text} | {a:g} s/module + {b:g} s | not enough converged sizes | - |")
    rows += ["", "| legs | modules | trials | converged | convergence time (s) | paper fit (s) | divergences per hour |",
             "|---|---|---|---|---|---|---|"]
    for g in sorted(res["groups"], key=lambda g: g["modules"]):
        rows.append(f"| {g['legs']} | {g['modules']} | {g['trials_done']} | {g['converged']} | "
                    f"{ms_text(g['convergence_s'], 0)} | {a * g['modules'] + b:g} | {ms_text(g['divergences_per_hour'], 2)} |")
    return rows


def rows(res):
    f = res["metrics"]["fit_to_60_modules"] or {}
    yield "fig4.per-module", "Fig. 4: convergence time per module (fit to 60 modules)", f"{PAPER_FIT[0]:g} s", \
        f"{fmt(f.get('per_module_s'), 1)} s"
    yield "fig4.offset", "Fig. 4: convergence time offset", f"{PAPER_FIT[1]:g} s", f"{fmt(f.get('offset_s'), 0)} s"


def _by_modules(groups: list, key: str):
    """Modules, means and standard deviations of `key` where it has a mean."""
    have = [g for g in groups if g[key]["mean"] is not None]
    return ([g["modules"] for g in have], [g[key]["mean"] for g in have],
            [g[key]["std"] for g in have])


def fig4a(res: dict):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    gs = sorted(res["groups"], key=lambda g: g["modules"])
    xs, ys, es = _by_modules(gs, "convergence_s")
    ax.errorbar(xs, ys, yerr=es, fmt="o-", color="tab:blue", capsize=3, label="measured (converged trials)")
    m = res["metrics"]
    span = [min([g["modules"] for g in gs] or [10]), max([g["modules"] for g in gs] or [90])]
    p = m["paper_fit"]
    ax.plot(span, [p["per_module_s"] * x + p["offset_s"] for x in span], "k--",
            label=f"paper: {p['per_module_s']:g} s/module + {p['offset_s']:g} s")
    f = m["fit_to_60_modules"] or m["fit_all"]
    if f:
        ax.plot(span, [f["per_module_s"] * x + f["offset_s"] for x in span], "tab:red",
                label=f"fit here: {f['per_module_s']:g} s/module + {f['offset_s']:g} s")
    ax.set(xlabel="modules", ylabel="convergence time (s)",
           title=plots.title(res, "Fig. 4(a): convergence time"))
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    return fig


def fig4b(res: dict):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    gs = sorted(res["groups"], key=lambda g: g["modules"])
    xs, ys, es = _by_modules(gs, "divergences_per_hour")
    ax.errorbar(xs, ys, yerr=es, fmt="o-", color="tab:blue", capsize=3, label="divergences per hour")
    ax.set(xlabel="modules", ylabel="divergences per hour of learning",
           title=plots.title(res, "Fig. 4(b): divergence"))
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    return fig


FIGURES = {"fig4a": fig4a, "fig4b": fig4b}
