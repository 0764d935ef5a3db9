"""The paper's figures from a sweep's results.json (matplotlib, PNG).
Each function returns the figure so tests can check its series."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"learning": ("tab:blue", "learning"), "random": ("tab:gray", "random movement"),
         "blind": ("tab:orange", "blind random search")}


def _title(res: dict, text: str) -> str:
    tag = " [QUICK: reduced trials and durations, not the paper's]" if res["quick"] else ""
    part = "" if res["complete"] else f" [partial: {res['trials_done']} trials]"
    return text + tag + part


def _curve(ax, g: dict, label=None):
    s = g["series"]
    color, name = STYLE.get(g["condition"], ("k", g["condition"]))
    if not s["n"]:
        return
    ax.errorbar(s["t_min"], s["mean_cms"], yerr=s["std_cms"], color=color, lw=1, elinewidth=0.5,
                capsize=0, label=f"{label or name} (n={s['n']})")


def _per_iteration_axis(ax, groups: list):
    """A right-hand axis in cm per iteration (velocity x T): the unit the
    authors' reward and logs most likely had (results/REPORT.md, "Units")."""
    periods = {g.get("period_s") or (round(g["series"]["t_min"][0] * 60 / g["series"]["window"], 2)
                                     if g["series"]["n"] else None) for g in groups} - {None}
    if len(periods) != 1:
        return
    T = periods.pop()
    sec = ax.secondary_yaxis("right", functions=(lambda v: v * T, lambda d: d / T))
    sec.set_ylabel(f"distance per iteration (cm, T = {T:g} s)")


def fig3(res: dict):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for g in res["groups"]:
        _curve(ax, g)
    for ev in res["metrics"]["events"]:
        ax.axvline(ev["t_min"], color="k", ls="--", lw=0.8)
        ax.annotate(ev["what"], (ev["t_min"], 1), xycoords=("data", "axes fraction"),
                    xytext=(3, -12), textcoords="offset points", fontsize=8)
    ax.set(xlabel="time (min)", ylabel="velocity (cm/s)",
           title=_title(res, "Fig. 3: crawler -> quadruped, fault, reactivation"))
    ax.set_ylim(bottom=0)
    _per_iteration_axis(ax, res["groups"])
    ax.legend(loc="lower right", fontsize=8)
    ax.title.set_fontsize(9)
    return fig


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
           title=_title(res, "Fig. 4(a): convergence time"))
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    return fig


def fig4b(res: dict):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    gs = sorted(res["groups"], key=lambda g: g["modules"])
    xs, ys, es = _by_modules(gs, "divergences_per_hour")
    ax.errorbar(xs, ys, yerr=es, fmt="o-", color="tab:blue", capsize=3, label="divergences per hour")
    ax.set(xlabel="modules", ylabel="divergences per hour of learning",
           title=_title(res, "Fig. 4(b): divergence"))
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    return fig


def _falls(res: dict, robot: str) -> str:
    """Fig. 6: the fall rates of the robot's learning trials, both tests."""
    lr = (res["metrics"].get("robots", {}).get(robot) or {}).get("learning")
    if not lr:
        return ""
    pct = lambda r: "-" if r is None else f"{100 * r:.0f} %"  # noqa: E731
    text = f"fell (ended the trial) {pct(lr.get('fall_rate'))} of {lr['trials_run']}"
    if lr.get("fall_rate_tilt") is not None:
        text += f"; tilt test {pct(lr['fall_rate_tilt'])}"
    if lr.get("authors_known"):
        text += f"; authors' test {pct(lr.get('fall_rate_authors'))}"
    if lr.get("paper_fall_rate") is not None:
        text += f"; paper {pct(lr['paper_fall_rate'])}"
    return f"  [learning: {text}]"


def _per_robot(res: dict, text: str):
    robots = list(dict.fromkeys(g["robot"] for g in res["groups"]))
    fig, axes = plt.subplots(len(robots), 1, figsize=(8, 3 * len(robots)), squeeze=False)
    for ax, robot in zip(axes[:, 0], robots):
        mine = [g for g in res["groups"] if g["robot"] == robot]
        for g in mine:
            _curve(ax, g)
        ax.set(ylabel="velocity (cm/s)")
        ax.set_title(robot + _falls(res, robot), fontsize=8)
        ax.set_ylim(bottom=0)
        _per_iteration_axis(ax, mine)
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("time (min)")
    fig.suptitle(_title(res, text), fontsize=9)
    fig.tight_layout()
    return fig


def fig5(res: dict):
    return _per_robot(res, "Fig. 5: gait tables on joint-limited ATRON")


def fig6(res: dict):
    return _per_robot(res, "Fig. 6: gait tables on M-TRAN (completed trials)")


FAMILY = {"paper": ("k", "paper's strategy"), "hill": ("tab:green", "CPG, hill climbing"),
          "spsa": ("tab:purple", "CPG, SPSA"), "cpg": ("tab:green", "CPG, hill climbing")}


def cpg(res: dict):
    """Velocity against time per robot: the paper's strategy and both CPG learners."""
    robots = res["metrics"]["robots"]
    fig, axes = plt.subplots(len(robots), 1, figsize=(8, 2.6 * len(robots)), squeeze=False)
    for ax, (robot, row) in zip(axes[:, 0], robots.items()):
        fallen = []
        for fam in ("paper", "hill", "spsa"):
            st = row.get(fam)
            if not st or not st["series"]["n"]:
                if st and st["fell"]:
                    fallen.append(f"{FAMILY[fam][1]}: no trial completed, {st['fell']}/{st['trials']} fell "
                                  f"(median at {st['fall_median_s'] / 60:.1f} min)")
                continue
            s, (color, name) = st["series"], FAMILY[fam]
            ax.errorbar(s["t_min"], s["mean_cms"], yerr=s["std_cms"], color=color, lw=1, elinewidth=0.5,
                        capsize=0, label=f"{name} (n={s['n']})")
        if fallen:  # no completed trial to draw: say why the curve is missing
            ax.text(0.02, 0.95, "\n".join(fallen), transform=ax.transAxes, va="top", fontsize=7)
        ax.set(ylabel="velocity (cm/s)", title=robot)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("time (min)")
    fig.suptitle(_title(res, "CPG learners against the paper's strategy"), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    return fig


def _links(res: dict, key: str, ylabel: str, text: str):
    robots = res["metrics"]["robots"]
    fig, axes = plt.subplots(len(robots), 2, figsize=(9, 2.8 * len(robots)), squeeze=False)
    for row_axes, (robot, fams) in zip(axes, robots.items()):
        missing = {0: [], 1: []}
        for fam, rows in fams.items():
            color, name = FAMILY[fam]
            for i, axis, other in ((0, "message_loss", "reward_loss"), (1, "reward_loss", "message_loss")):
                shown = [r for r in rows if r[other] == 0]
                pts = [r for r in shown if r[key]["mean"] is not None]
                if not sum(r["completed"] for r in shown):  # say why a family has no curve
                    fell = sum(r["fell"] for r in shown)
                    missing[i].append(f"{name}: no trial completed ({fell}/{sum(r['trials'] for r in shown)} fell)")
                row_axes[i].errorbar([100 * r[axis] for r in pts], [r[key]["mean"] for r in pts],
                                     yerr=[r[key]["std"] for r in pts], fmt="o-", color=color, capsize=3,
                                     label=name)
        for i, lines in missing.items():
            if lines:
                row_axes[i].text(0.02, 0.05, "\n".join(lines), transform=row_axes[i].transAxes, fontsize=7)
        row_axes[0].set(ylabel=ylabel, title=f"{robot}: message loss", xlabel="message loss (%)")
        row_axes[1].set(title=f"{robot}: reward loss", xlabel="reward loss (%)")
        for ax in row_axes:
            ax.set_ylim(bottom=0)
            ax.legend(fontsize=7)
    fig.suptitle(_title(res, text), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def links_velocity(res: dict):
    return _links(res, "final_velocity_cms", "final velocity (cm/s)", "Learning when the links fail: final velocity")


def links_time(res: dict):
    return _links(res, "t90_s", "time to 90 % (s)", "Learning when the links fail: time to 90 % of the final velocity")


FIGURES = {"fig3": {"fig3": fig3}, "fig4": {"fig4a": fig4a, "fig4b": fig4b},
           "fig5": {"fig5": fig5}, "fig6": {"fig6": fig6}, "cpg": {"cpg": cpg},
           "links": {"links-velocity": links_velocity, "links-time": links_time}}


def write(res: dict, analysis: str, folder: Path) -> list[Path]:
    out = []
    for name, fn in FIGURES[analysis].items():
        fig = fn(res)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=110, metadata={"Software": None})
        plt.close(fig)
        out.append(path)
    return out
