"""Fig. 3 (paper V-A): the crawler self-reconfigures into a quadruped, a
leg fails, and is reactivated; learning against random movement.

Paper numbers: none; its claims are qualitative (CLAIMS below, in
fig3_claims)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from .. import plots
from ..plots import plt
from ..records import ms, rnd
from ..text import fmt, ms as ms_text

PHASES = ["crawler", "quadruped", "fault", "reactivated"]


def metrics(groups, objs, sweep) -> dict:
    cond = sweep.conditions[0]
    n = cond.iterations
    marks = [0] + [ev["iteration"] for ev in cond.experiment_doc.get("events", [])] + [n]
    out = {"events": [{"iteration": ev["iteration"], "t_min": rnd(ev["iteration"] * cond.experiment_doc["period"] / 60, 3),
                       "what": next(k for k in ("reconfigure", "sequence", "fault", "reactivate") if k in ev)}

                      for ev in cond.experiment_doc.get("events", [])], "phases": []}
    raw = {g.cond.label: [r["velocity_mps"] for r in g.selected()[0]] for g in objs}
    for i, name in enumerate(PHASES[:len(marks) - 1]):
        a, b = marks[i], marks[i + 1]
        late, early = max(a, b - max(1, (b - a) // 5)), min(b, a + max(1, (b - a) // 10))
        row = {"phase": name, "iterations": [a, b]}
        for label, v in raw.items():
            row[label] = {"late_cms": ms([np.mean(x[late:b]) * 100 for x in v if len(x) >= b]),
                          "early_cms": ms([np.mean(x[a:early]) * 100 for x in v if len(x) >= b])}
        out["phases"].append(row)
    out["reconfiguration"] = _reconfiguration(objs, cond.experiment_doc.get("events", []))
    return out


def _reconfiguration(objs, events) -> dict:
    """The reconfiguration as motion (a `sequence` event): how the trials'
    sequences ended, how long they took, and the velocity in the iteration
    before, during (its reward is marked in the log) and after it."""
    k = next((ev["iteration"] for ev in events if "sequence" in ev), None)
    if k is None:
        return {}
    out = {"iteration": k}
    for g in objs:
        recs = g.selected()[0]
        rc = [x for r in recs for x in r.get("reconfigurations", []) if x["iteration"] == k]
        v = [r["velocity_mps"] for r in recs if len(r["velocity_mps"]) > k + 1]
        out[g.cond.label] = {
            "done": sum(x["outcome"] == "done" for x in rc), "trials": len(recs),
            "duration_s": ms([x["duration_s"] for x in rc if x["outcome"] == "done"]),
            "before_cms": ms([x[k - 1] * 100 for x in v]), "during_cms": ms([x[k] * 100 for x in v]),
            "after_cms": ms([x[k + 1] * 100 for x in v])}
    return out


def _phases(res):
    return {p["phase"]: p for p in res["metrics"]["phases"]}


def _phase(res, name, c="learning", when="late_cms"):
    return _phases(res).get(name, {}).get(c, {}).get(when, {})


def fig3_claims(res) -> list[tuple[str, str, str, dict, dict]]:
    """The paper's qualitative points on Fig. 3 (V-A) as (text, paper, got,
    a, b): got is "yes" when mean a < mean b."""
    ph = _phases(res)
    out = []

    def claim(text, a, b, paper="yes"):
        ok = a.get("mean") is not None and b.get("mean") is not None
        got = ("yes" if a["mean"] < b["mean"] else "no") if ok else "-"
        out.append((text, paper, got, a, b))
    early = lambda n: _phase(res, n, when="early_cms")  # noqa: E731
    late = lambda n, c="learning": _phase(res, n, c)  # noqa: E731
    if {"crawler", "quadruped"} <= ph.keys():
        claim("velocity drops after self-reconfiguration (first 10 % of quadruped < end of crawler)",
              early("quadruped"), late("crawler"))
        claim("learning regains velocity as a quadruped (first 10 % < last 20 %)", early("quadruped"), late("quadruped"))
    if {"quadruped", "fault"} <= ph.keys():
        claim("velocity drops after the fault", early("fault"), late("quadruped"))
        claim("learning regains velocity with the fault", early("fault"), late("fault"))
    if {"fault", "reactivated"} <= ph.keys():
        claim("velocity drops on reactivation (first 10 % reactivated < end of fault)",
              early("reactivated"), late("fault"), paper="no")
        claim("velocity rises again after reactivation", late("fault"), late("reactivated"))
    for name in ph:
        claim(f"learning beats random movement, end of {name}", late(name, "random"), late(name))
    return out


def table(res):
    rows = ["| quantity | paper | measured | difference |", "|---|---|---|---|"]
    T = res["groups"][0].get("period_s") if res["groups"] else None
    for name in _phases(res):
        for c in ("learning", "random"):
            m = _phase(res, name, c)
            per_it = f" = {ms_text({k: v * T if v is not None else None for k, v in m.items() if k != 'n'}, 1)} cm per iteration" \
                if T and m.get("mean") is not None else ""
            rows.append(f"| {c}, end of {name} phase (last 20 %) | not stated | {ms_text(m, 2)} cm/s{per_it} | - |")
    for text, paper, got, a, b in fig3_claims(res):
        rows.append(f"| {text} | {paper} | {got} ({fmt(a.get('mean'), 2)} vs {fmt(b.get('mean'), 2)} cm/s) | "
                    f"{'same' if got == paper else 'differs' if got != '-' else '-'} |")
    return rows + _reconf_table(res["metrics"].get("reconfiguration") or {})


def _reconf_table(rc: dict) -> list[str]:
    """The reconfiguration as motion: its outcome, duration and the velocity
    around it (iteration k is the one it runs in)."""
    if not rc:
        return []
    k = rc["iteration"]
    rows = ["", f"Self-reconfiguration as motion (robots/sequences/, iteration {k}):", "",
            "| condition | target reached | duration, s | velocity it. {0}, cm/s | during it. {1} | after it. {2} |"
            .format(k - 1, k, k + 1), "|---|---|---|---|---|---|"]
    for label, c in rc.items():
        if label == "iteration":
            continue
        rows.append(f"| {label} | {c['done']} / {c['trials']} | {ms_text(c['duration_s'], 2)} | {ms_text(c['before_cms'], 2)} | "
                    f"{ms_text(c['during_cms'], 2)} | {ms_text(c['after_cms'], 2)} |")
    return rows


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:60]


def rows(res):
    """The paper's numbers as (key, quantity, paper, value) for the
    previous/new table (compare.py)."""
    for text, paper, got, a, b in fig3_claims(res):
        yield f"fig3.{_slug(text)}", f"Fig. 3: {text}", paper, \
            f"{got} ({fmt(a.get('mean'), 2)} vs {fmt(b.get('mean'), 2)} cm/s)"


def rebuild_section(root: Path, quick: bool) -> list[str]:
    """Fig. 3 with the motion (fig3) against the world rebuilt (fig3-rebuild),
    phase by phase, learning trials."""
    tag = "-quick" if quick else ""
    paths = [root / f"fig3{tag}" / "results.json", root / f"fig3-rebuild{tag}" / "results.json"]
    if not all(p.is_file() for p in paths):
        return [f"## Fig. 3: reconfiguration as motion against the world rebuilt", "",
                f"Not both run (`make fig3 fig3-rebuild{' QUICK=1' if quick else ''}`).", ""]
    motion, rebuild = [{p["phase"]: p for p in json.loads(x.read_text())["metrics"]["phases"]} for x in paths]
    out = ["## Fig. 3: reconfiguration as motion against the world rebuilt", "",
           "Learning trials, cm/s (mean +- sd); the motion is the default (`make fig3`), the rebuilt world "
           f"the option (`make fig3-rebuild`).", "",
           "| phase | motion, first 10 % | rebuilt, first 10 % | motion, last 20 % | rebuilt, last 20 % |",
           "|---|---|---|---|---|"]
    for name in motion:
        a, b = motion[name].get("learning", {}), rebuild.get(name, {}).get("learning", {})
        out.append(f"| {name} | {ms_text(a.get('early_cms', {}), 2)} | {ms_text(b.get('early_cms', {}), 2)} | "
                   f"{ms_text(a.get('late_cms', {}), 2)} | {ms_text(b.get('late_cms', {}), 2)} |")
    return out + [""]


def fig3(res: dict):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for g in res["groups"]:
        plots.curve(ax, g)
    for ev in res["metrics"]["events"]:
        ax.axvline(ev["t_min"], color="k", ls="--", lw=0.8)
        ax.annotate(ev["what"], (ev["t_min"], 1), xycoords=("data", "axes fraction"),
                    xytext=(3, -12), textcoords="offset points", fontsize=8)
    ax.set(xlabel="time (min)", ylabel="velocity (cm/s)",
           title=plots.title(res, "Fig. 3: crawler -> quadruped, fault, reactivation"))
    ax.set_ylim(bottom=0)
    plots.per_iteration_axis(ax, res["groups"])
    ax.legend(loc="lower right", fontsize=8)
    ax.title.set_fontsize(9)
    return fig


FIGURES = {"fig3": fig3}
