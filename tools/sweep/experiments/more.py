"""More trials where a verdict reads "cannot tell" and a few more decide it
(issue 27): the Fig. 6 walkers' fall-over rates (sweep fig6-falls) and
Fig. 4 at 70-90 modules (fig4-more).  Each is a sweep of its own, analysed
as the figure it extends, whose seeds continue that figure's trials
(`first_seed_trial`), so its trials add to the figure's and none repeats
one; this section gives each on its own and pooled with the figure's.  The
aim and the cost of each are written once, in its sweep file's comment."""
from __future__ import annotations

import json
from pathlib import Path

from .. import spec as sp
from .. import stats
from . import fig4, fig6

SWEEPS = ["fig6-falls", "fig4-more"]
EXTENDS = {"fig6-falls": "fig6", "fig4-more": "fig4"}


def _load(root: Path, tag: str) -> dict | None:
    p = root / tag / "results.json"
    return json.loads(p.read_text()) if p.is_file() else None


def plan(name: str) -> str:
    """The sweep file's leading comment: what it aims at and what it costs."""
    lines = []
    for line in sp.sweep_path(name).read_text().splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# ").rstrip())
    return " ".join(lines)


def _falls(res: dict | None, robot: str) -> tuple[int, int]:
    row = ((res or {}).get("metrics", {}).get("robots", {}).get(robot) or {}).get("learning") or {}
    return row.get("fell", 0), row.get("trials_run", 0)


def fall_rows(root: Path) -> list[dict]:
    """Per walker: the fall-over share of fig6-falls' trials alone and pooled
    with fig6's, against the paper's (Wilson; Fisher against its counts)."""
    base, more = _load(root, "fig6"), _load(root, "fig6-falls")
    out = []
    for robot in ("mtran-mini-walker", "mtran-walker"):
        paper = 100 * fig6.PAPER_FALL[robot]
        pc = stats.counts_from_percent(paper, fig6.PAPER_COMPLETED)
        (k0, n0), (k1, n1) = _falls(base, robot), _falls(more, robot)
        if not n1:  # fig6's own rates are in its section
            continue
        for what, k, n in (("fig6-falls alone", k1, n1), ("pooled with fig6's", k0 + k1, n0 + n1)):
            w = stats.wilson(k, n)
            out.append(stats.comparison(
                f"{robot}, learning trials ended by a fall, {what}", paper, 100 * w["rate"], 100 * w["lo"],
                100 * w["hi"], effect=fig6.FALL_EFFECT, unit="%", n=n,
                how=f"Wilson; {k} of {n}; Fisher exact against the paper's {pc['k']} of {pc['n']}: p = "
                    f"{stats.fisher(k, n, pc['k'], pc['n']):.2f}" + ("; fig6's part stopped at its 10th completed "
                                                                    "trial" if what.startswith("pooled") else "")))
    return out


def _sizes(res: dict | None) -> dict[int, dict]:
    return {g["modules"]: g for g in (res or {}).get("groups", [])}


def convergence_rows(root: Path) -> list[str]:
    """Per size of fig4-more: the Kaplan-Meier median convergence time and
    the divergences per hour after convergence, alone and pooled with fig4's."""
    base, more = _sizes(_load(root, "fig4")), _sizes(_load(root, "fig4-more"))
    rows = []
    for modules, g in sorted(more.items()):
        for what, per in (("fig4-more alone", g["per_trial"]),
                          ("pooled with fig4's", g["per_trial"] + base.get(modules, {}).get("per_trial", []))):
            km = stats.km_median([p["converged_s"] if p["converged_s"] is not None else p["end_s"] for p in per],
                                 [p["converged_s"] is not None for p in per])
            rate = stats.poisson_rate(sum(p["divergences"] for p in per),
                                      sum(p["exposure_h"] for p in per if p["exposure_h"] is not None))
            rows.append(f"| {modules} | {what} | {len(per)} | {sum(p['converged_s'] is not None for p in per)} | "
                        f"{fig4._km(km)} | {fig4._rate(rate)} |")
    return rows


def convergence_table(root: Path) -> list[str]:
    rows = convergence_rows(root)
    if not rows:
        return []
    return ["| modules | trials | n | converged | KM median convergence, s (95 %) | divergences per hour "
            "after convergence (95 %) |", "|---|---|---|---|---|---|"] + rows + [""]


def section(root: Path) -> list[str]:
    """The plans and states; report.py adds fall_rows as comparison rows
    and convergence_table."""
    out = ["## More trials where a verdict reads \"cannot tell\"", ""]
    for name in SWEEPS:
        res = _load(root, name)
        state = (f"{'complete' if res['complete'] else 'PARTIAL'}, {res['trials_done']} trials" if res else
                 f"not run yet: `python -m sweep run {name} --workers 2`")
        out += [f"**{name}** ({state}). Plan (tools/experiments/sweeps/{name}.yaml): {plan(name)}", ""]
    return out
