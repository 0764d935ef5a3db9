"""Beyond the paper (issue 18): learning when the links fail (message loss,
reward loss), the paper's strategy against the CPG."""
from __future__ import annotations

from ..plots import plt, title
from ..stats import VERSUS_RULE, versus
from ..text import falls
from .cpg import FAMILY, ci_text, eval_every, family_stats


def metrics(groups, objs, sweep) -> dict:
    """Per family and robot, one row per link setting."""
    out: dict = {}
    for g in objs:
        fam, robot, m, r = g.cond.label.split("-")
        links = g.cond.experiment_doc.get("links", {})
        every = 1 if fam == "paper" else eval_every(g.cond)  # the CPG: its incumbent (cpg.py)
        stats = family_stats(g.selected()[0], g.cond.iterations, every)
        for key in ("series", "exploring_series", "per_trial"):
            stats.pop(key)
        stats.update({"message_loss": links.get("loss", 0), "reward_loss": links.get("reward_loss", 0)})
        out.setdefault(robot, {}).setdefault(fam, []).append(stats)
    for robot in out.values():
        for rows in robot.values():
            rows.sort(key=lambda x: (x["reward_loss"], x["message_loss"]))
            base = next((x for x in rows if x["message_loss"] == 0 and x["reward_loss"] == 0), None)
            for x in rows:
                if base and x is not base:
                    x["vs_no_loss"] = versus(x["final_velocity_cms"], base["final_velocity_cms"])
    return {"robots": out}


def table(res):
    rows = ["| robot | strategy | message loss | reward loss | final velocity (cm/s) | time to 90 % (s) | "
            "climb factor | fell/trials (median robot time of the falls) | upside down: trials | completed |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for robot, fams in res["metrics"]["robots"].items():
        for fam, settings in fams.items():
            base = next((x for x in settings if x["message_loss"] == 0 and x["reward_loss"] == 0), None)
            for x in settings:
                rel = ""
                if base and base["final_velocity_cms"]["mean"] and x["final_velocity_cms"]["mean"] is not None \
                        and x is not base:
                    rel = (f" ({100 * x['final_velocity_cms']['mean'] / base['final_velocity_cms']['mean']:.0f} % "
                           f"of no loss; {x['vs_no_loss']})")
                rows.append(f"| {robot} | {'paper' if fam == 'paper' else 'CPG hill climbing'} | "
                            f"{100 * x['message_loss']:.0f} % | {100 * x['reward_loss']:.0f} % | "
                            f"{ci_text(x['final_velocity_cms'], 2)}{rel} | {ci_text(x['t90_s'], 0)} | "
                            f"{ci_text(x['climb_factor'], 1)} | {falls(x)} | "
                            f"{x['upside_down_s']['trials']}/{x['upside_down_s']['of']} | {x['completed']} |")
    rows += ["", "Final velocity, time to 90 % and climb factor as in the CPG table (the CPG's incumbent, "
             "measured in its greedy evaluation iterations; the paper's strategy over all iterations), "
             "mean [95 % Student t interval] over completed trials. Against no loss (final velocity): "
             f"{VERSUS_RULE}.",
             "", "The paper's strategy sends messages only as its fallback clock (SYNC, when a reward "
             "broadcast is missed): with every reward received, message loss cannot change it, so its "
             "rows for message loss alone repeat the no-loss trials exactly. The CPG's coupling uses "
             "every message."]
    return rows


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
    fig.suptitle(title(res, text), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def links_velocity(res: dict):
    return _links(res, "final_velocity_cms", "final velocity (cm/s)", "Learning when the links fail: final velocity")


def links_time(res: dict):
    return _links(res, "t90_s", "time to 90 % (s)", "Learning when the links fail: time to 90 % of the final velocity")


MAKE_TARGET = "fig-links"  # beyond the paper: its own section in the report (experiments/__init__.py)
FIGURES = {"links-velocity": links_velocity, "links-time": links_time}
