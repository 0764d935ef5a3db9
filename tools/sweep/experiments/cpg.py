"""Beyond the paper (issue 18): CPG learners (hill climbing, SPSA) against
the paper's strategy on the robots of Figs. 3, 5 and 6."""
from __future__ import annotations

from pathlib import Path

from ..plots import plt, title
from ..records import family_stats
from ..stats import fall_share, versus
from ..text import falls, ms as ms_text

# Where the paper's strategy ran each robot: (sweep, condition).
PAPER_RUNS = {"atron-crawler": ("fig3", "learning")}
PAPER_RUNS.update({r: ("fig5", "learning") for r in
                   ("atron-snake7", "atron-millipede2", "atron-millipede3", "atron-quadrupedal-gt")})
PAPER_RUNS.update({r: ("fig6", "learning") for r in ("mtran-caterpillar", "mtran-mini-walker", "mtran-walker")})

FAMILY = {"paper": ("k", "paper's strategy"), "hill": ("tab:green", "CPG, hill climbing"),
          "spsa": ("tab:purple", "CPG, SPSA"), "cpg": ("tab:green", "CPG, hill climbing")}


def paper_records(robot: str, n_iter: int) -> tuple[list[dict], str | None]:
    """The paper's strategy on `robot` from its figure's trials on disk, cut
    to the first n_iter iterations: a trial that ran them counts as
    completed, one that ended earlier keeps its outcome."""
    from .. import runner
    from .. import spec as sp
    name, label = PAPER_RUNS.get(robot, (None, None))
    root = sp.results_root()
    if name is None or not (root / name / "results.json").is_file():
        return [], None
    groups = [g for g in runner.groups_of(sp.load(name, quick=False), root, keep_logs=True)
              if g.cond.label == label and Path(g.robot).stem == robot]
    out = []
    for g in groups:
        for r in g.selected()[0]:
            v = r["velocity_mps"]
            ran = len(v) >= n_iter
            out.append({"velocity_mps": v[:n_iter], "period_s": r["period_s"], "trial": r["trial"],
                        "outcome": "completed" if ran else r["outcome"]})
    return out, name


def metrics(groups, objs, sweep) -> dict:
    robots: dict = {}
    for g in objs:
        recs, _ = g.selected()
        fam = g.cond.label.split("-")[0]
        robots.setdefault(Path(g.robot).stem, {"iterations": g.cond.iterations})[fam] = \
            family_stats(recs, g.cond.iterations)
    for robot, row in robots.items():
        recs, source = paper_records(robot, row["iterations"])
        row["paper"] = family_stats(recs, row["iterations"]) if recs else None
        row["paper_source"] = source
        if row["paper"]:
            for fam in ("hill", "spsa"):
                if fam in row:
                    row[f"{fam}_vs_paper"] = {
                        "final_velocity": versus(row[fam]["final_velocity_cms"], row["paper"]["final_velocity_cms"]),
                        "t90": versus(row[fam]["t90_s"], row["paper"]["t90_s"], higher_better=False),
                        "falls": versus(fall_share(row[fam]), fall_share(row["paper"]), higher_better=False)}
    return {"robots": robots}


def _st(row: dict | None, key: str, nd=1) -> str:
    return ms_text(row[key], nd) if row else "-"


def table(res):
    rows = ["| robot | iterations | final velocity (cm/s): paper / CPG hill / CPG SPSA | "
            "time to 90 % (s): paper / hill / SPSA | fell/trials (median robot time of the falls): paper, hill, SPSA | "
            "hill vs paper (velocity; time; falls) | SPSA vs paper (velocity; time; falls) |",
            "|---|---|---|---|---|---|---|"]
    for robot, r in res["metrics"]["robots"].items():
        p, h, sp_ = r.get("paper"), r.get("hill"), r.get("spsa")

        def vs(fam):
            v = r.get(f"{fam}_vs_paper")
            return f"{v['final_velocity']}; {v['t90']}; {v['falls']}" if v else "no paper results on disk"
        src = f" (from {r['paper_source']})" if r.get("paper_source") else ""
        rows.append(f"| {robot} | {r['iterations']} | {_st(p, 'final_velocity_cms', 2)}{src} / "
                    f"{_st(h, 'final_velocity_cms', 2)} / {_st(sp_, 'final_velocity_cms', 2)} | "
                    f"{_st(p, 't90_s', 0)} / {_st(h, 't90_s', 0)} / {_st(sp_, 't90_s', 0)} | "
                    f"{falls(p)}, {falls(h)}, {falls(sp_)} | {vs('hill')} | {vs('spsa')} |")
    rows += ["", "Better or worse: the means differ by more than twice the standard error of their "
             "difference (velocity and time over completed trials, falls as the share of all trials); "
             "a shorter time to 90 % and fewer falls are better. The paper's strategy is "
             "its figure's trials on disk, cut to the same number of iterations."]
    return rows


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
    fig.suptitle(title(res, "CPG learners against the paper's strategy"), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    return fig


FIGURES = {"cpg": cpg}
