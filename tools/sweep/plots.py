"""What the experiments' figures share (matplotlib, PNG): titles that say
QUICK or partial, velocity curves, the cm-per-iteration axis, one panel
per robot, and writing the files. Each figure function returns the figure
so tests can check its series."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"learning": ("tab:blue", "learning"), "random": ("tab:gray", "random movement"),
         "blind": ("tab:orange", "blind random search"),
         "basic": ("tab:green", "basic strategy (no gait table)"),
         "basic-random": ("tab:olive", "random movement, basic controller")}


def title(res: dict, text: str) -> str:
    tag = " [QUICK: reduced trials and durations, not the paper's]" if res["quick"] else ""
    part = "" if res["complete"] else f" [partial: {res['trials_done']} trials]"
    return text + tag + part


def curve(ax, g: dict, label=None):
    s = g["series"]
    color, name = STYLE.get(g["condition"], ("k", g["condition"]))
    if not s["n"]:
        return
    ax.errorbar(s["t_min"], s["mean_cms"], yerr=s["std_cms"], color=color, lw=1, elinewidth=0.5,
                capsize=0, label=f"{label or name} (n={s['n']})")


def per_iteration_axis(ax, groups: list):
    """A right-hand axis in cm per iteration (velocity x T): the unit the
    authors' reward and logs most likely had (results/REPORT.md, "Units")."""
    periods = {g.get("period_s") or (round(g["series"]["t_min"][0] * 60 / g["series"]["window"], 2)
                                     if g["series"]["n"] else None) for g in groups} - {None}
    if len(periods) != 1:
        return
    T = periods.pop()
    sec = ax.secondary_yaxis("right", functions=(lambda v: v * T, lambda d: d / T))
    sec.set_ylabel(f"distance per iteration (cm, T = {T:g} s)")


def per_robot(res: dict, text: str, note=lambda res, robot: ""):
    """One panel of velocity curves per robot; note(res, robot) extends its title."""
    robots = list(dict.fromkeys(g["robot"] for g in res["groups"]))
    fig, axes = plt.subplots(len(robots), 1, figsize=(8, 3 * len(robots)), squeeze=False)
    for ax, robot in zip(axes[:, 0], robots):
        mine = [g for g in res["groups"] if g["robot"] == robot]
        for g in mine:
            curve(ax, g)
        ax.set(ylabel="velocity (cm/s)")
        ax.set_title(robot + note(res, robot), fontsize=8)
        ax.set_ylim(bottom=0)
        per_iteration_axis(ax, mine)
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("time (min)")
    fig.suptitle(title(res, text), fontsize=9)
    fig.tight_layout()
    return fig


def write(res: dict, figures: dict, folder: Path) -> list[Path]:
    """figures: {file stem: function of res}, as each experiment's FIGURES."""
    out = []
    for name, fn in figures.items():
        fig = fn(res)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=110, metadata={"Software": None})
        plt.close(fig)
        out.append(path)
    return out
