"""Fig. 3 (paper V-A): the crawler self-reconfigures into a quadruped, a
leg fails, and is reactivated; learning against random movement.

Paper numbers: none; its claims are about the shape of the curve (V-A):
"After both the self-reconfiguration and module fault, we observe a drop in
fitness ... the learning system is able to adapt ... and regain a higher
velocity. In the case there a leg module is reactivated there is no initial
drop in fitness, but afterwards ... the average velocity increases again";
and the learning curve lies above the random one. Each is measured as an
effect with its 95 % interval and judged by stats.sign_verdict:

- the transient of an event at iteration k: a trial's mean velocity over the
  first 5 (and 10) iterations after it minus its mean over the 20 before,
  paired over trials (stats.diff_ci). "After" starts at k for a fault or a
  reactivation (they apply at the start of iteration k) and at k + 1 for a
  reconfiguration (iteration k's reward mixes the motion with the gait);
- the recovery over the phase: its last 20 % minus its first 10 iterations
  after the event, paired;
- learning against random: the phase's last 20 %, learning minus random
  (Welch);
- "no initial drop" on reactivation (claim "none"): agrees when the interval
  of the first-5 difference holds 0 and is narrower than EFFECT_NONE of the
  velocity before, the smallest drop we would call one.

The fault's validation (tools/reconf/ablation.py, results/fig3/ablation.json):
what holding each module at each angle costs a frozen learned gait, with
intervals over the learned gaits (ablation_table)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
from scipy import stats as st

from .. import plots, stats
from ..plots import plt
from ..records import ms, rnd
from ..spec import results_root
from ..text import fmt, ms as ms_text

PHASES = ["crawler", "quadruped", "fault", "reactivated"]
BEFORE, AFTER = 20, (5, 10)     # iterations in the transient windows
EFFECT_NONE = 0.10              # "no drop": narrower than 10 % of the velocity before
EVENT_NAMES = {"sequence": "reconfiguration", "reconfigure": "reconfiguration", "fault": "fault",
               "reactivate": "reactivation"}
# The paper's claim per event: the first iterations after it against the 20 before,
# and the phase's end against its start.
CLAIMS = {"reconfiguration": ("drop", "rise"), "fault": ("drop", "rise"), "reactivation": ("none", "rise")}


def _what(ev: dict) -> str:
    return next(k for k in ("reconfigure", "sequence", "fault", "reactivate") if k in ev)


def _r(d: dict) -> dict:
    return {k: (rnd(v, 4) if isinstance(v, float) else v) for k, v in d.items()}


def metrics(groups, objs, sweep) -> dict:
    cond = sweep.conditions[0]
    n = cond.iterations
    events = cond.experiment_doc.get("events", [])
    marks = [0] + [ev["iteration"] for ev in events] + [n]
    out = {"events": [{"iteration": ev["iteration"], "t_min": rnd(ev["iteration"] * cond.experiment_doc["period"] / 60, 3),
                       "what": _what(ev)} for ev in events], "phases": []}
    raw = {g.cond.label: [r["velocity_mps"] for r in g.selected()[0]] for g in objs}
    for i, name in enumerate(PHASES[:len(marks) - 1]):
        a, b = marks[i], marks[i + 1]
        late, early = max(a, b - max(1, (b - a) // 5)), min(b, a + max(1, (b - a) // 10))
        row = {"phase": name, "iterations": [a, b]}
        for label, v in raw.items():
            row[label] = {"late_cms": ms([np.mean(x[late:b]) * 100 for x in v if len(x) >= b]),
                          "early_cms": ms([np.mean(x[a:early]) * 100 for x in v if len(x) >= b])}
        if {"learning", "random"} <= raw.keys():
            lv = [np.mean(x[late:b]) * 100 for x in raw["learning"] if len(x) >= b]
            rv = [np.mean(x[late:b]) * 100 for x in raw["random"] if len(x) >= b]
            row["learning_minus_random_cms"] = _r(stats.diff_ci(rv, lv))
        out["phases"].append(row)
    out["effects"] = _effects(raw, events, marks)
    out["reconfiguration"] = _reconfiguration(objs, events)
    out["ablation"] = ablation(results_root() / sweep.tag / "ablation.json")
    return out


def _effects(raw: dict, events: list, marks: list) -> list[dict]:
    """Per event and condition: the velocity before it (its last BEFORE
    iterations, within its phase: a QUICK run's phases are shorter), the
    first 5 and 10 iterations after it, their paired differences, and the
    recovery over the phase (its last 20 % minus the first 10 after the
    event), cm/s."""
    out = []
    for j, ev in enumerate(events):
        k, end = ev["iteration"], marks[j + 2]
        start = k + 1 if _what(ev) in ("sequence", "reconfigure") else k
        late = max(start, end - max(1, (end - k) // 5))
        row = {"event": EVENT_NAMES[_what(ev)], "iteration": k, "after_from": start}
        for label, vs in raw.items():
            vs = [np.asarray(v) * 100 for v in vs if len(v) >= end]
            before = [float(v[max(marks[j], k - BEFORE):k].mean()) for v in vs]
            c = {"n": len(vs), "before_cms": _r(stats.mean_ci(before)), "late_cms": _r(stats.mean_ci([float(v[late:end].mean()) for v in vs]))}
            for w in AFTER:
                after = [float(v[start:start + w].mean()) for v in vs]
                c[f"after{w}_cms"] = _r(stats.mean_ci(after))
                c[f"d{w}_cms"] = _r(stats.diff_ci(before, after, paired=True))
            first = [float(v[start:start + AFTER[1]].mean()) for v in vs]
            c["recovery_cms"] = _r(stats.diff_ci(first, [float(v[late:end].mean()) for v in vs], paired=True))
            row[label] = c
        out.append(row)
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


def ablation(path: Path) -> dict | None:
    """results/fig3/ablation.json as intervals: per module and angle, the
    velocity lost when it is held (frozen gait minus held, cm/s, paired
    over the learned gaits) and that loss as a share of the frozen gait."""
    if not path.is_file():
        return None
    d = json.loads(path.read_text())
    gaits = d["gaits"]
    free = [g["frozen_mps"] * 100 for g in gaits]
    rows = []
    for m in d["modules"]:
        for a in d["angles_deg"]:
            held = [g["held_mps"][m][a] * 100 for g in gaits]
            loss = stats.diff_ci(held, free, paired=True)
            base = float(np.mean(free))
            rows.append({"module": m, "angle_deg": a, "held_cms": _r(stats.mean_ci(held)), "loss_cms": _r(loss),
                         "loss_share": _r({k: (loss[k] / base if loss[k] is not None and base else None)
                                           for k in ("mean", "lo", "hi")})})
    return {"source": "results/fig3/ablation.json", "command": d["command"], "sequence": d["sequence"],
            "profile": d["profile"], "fault": d["fault"], "learn_iterations": d["learn_iterations"],
            "warmup": d["warmup"], "iterations": d["iterations"], "n": len(gaits),
            "actions": [g["actions"] for g in gaits],
            "frozen_cms": _r(stats.mean_ci(free)),
            "learning_cms": _r(stats.mean_ci([g["learning_last20_mps"] * 100 for g in gaits])), "rows": rows}


def _phases(res):
    return {p["phase"]: p for p in res["metrics"]["phases"]}


def _phase(res, name, c="learning", when="late_cms"):
    return _phases(res).get(name, {}).get(c, {}).get(when, {})


def _ci(d, nd=2, sign="+"):
    """mean [lo, hi]; sign "+" for a difference, "" for a level."""
    if not d or d.get("mean") is None:
        return "-"
    if d.get("lo") is None:
        return f"{d['mean']:{sign}.{nd}f}"
    return f"{d['mean']:{sign}.{nd}f} [{d['lo']:{sign}.{nd}f}, {d['hi']:{sign}.{nd}f}]"


def comparisons(res) -> list[dict]:
    """The paper's shape claims on Fig. 3 as effects with 95 % intervals,
    judged by the one rule (stats.sign_verdict)."""
    out = []
    for e in res["metrics"].get("effects", []):
        c = e.get("learning")
        if not c:
            continue
        drop_claim, rec_claim = CLAIMS[e["event"]]
        d = c["d5_cms"]
        before = c["before_cms"]["mean"]
        effect = EFFECT_NONE * before if drop_claim == "none" and before else None
        text = {"drop": "drops", "none": "does not drop", "rise": "rises"}[drop_claim]
        how = (f"first 5 iterations after it (from {e['after_from']}) minus the 20 before, paired t over {c['n']} "
               "learning trials" + (f"; no drop = narrower than {EFFECT_NONE:.0%} of the velocity before "
                                    f"({effect:.2f} cm/s)" if effect else ""))
        out.append(stats.comparison(f"Fig. 3: velocity {text} after the {e['event']} (iteration {e['iteration']})",
                                    0, d["mean"], d["lo"], d["hi"], claim=drop_claim, effect=effect, unit="cm/s",
                                    n=d["n"], how=how, paper_text={"drop": "a drop", "none": "no initial drop",
                                                                   "rise": "a rise"}[drop_claim]))
        r = c["recovery_cms"]
        out.append(stats.comparison(f"Fig. 3: learning regains velocity after the {e['event']}", 0, r["mean"],
                                    r["lo"], r["hi"], claim=rec_claim, unit="cm/s", n=r["n"],
                                    paper_text="regains (a rise)",
                                    how="the phase's last 20 % minus its first 10 iterations after the event, paired t"))
    for p in res["metrics"]["phases"]:
        d = p.get("learning_minus_random_cms")
        if d:
            out.append(stats.comparison(f"Fig. 3: learning above random movement, end of the {p['phase']} phase", 0,
                                        d["mean"], d["lo"], d["hi"], claim="rise", unit="cm/s", n=d["n"],
                                        paper_text="above",
                                        how="last 20 % of the phase, learning minus random, Welch t"))
    return out


def table(res):
    rows = ["| quantity | learning | random |", "|---|---|---|"]
    T = res["groups"][0].get("period_s") if res["groups"] else None
    for name in _phases(res):
        cells = []
        for c in ("learning", "random"):
            m = _phase(res, name, c)
            per_it = f" ({ms_text({k: v * T if v is not None else None for k, v in m.items() if k != 'n'}, 1)} cm per iteration)" \
                if T and m.get("mean") is not None else ""
            cells.append(f"{ms_text(m, 2)} cm/s{per_it}")
        rows.append(f"| end of {name} phase (last 20 %, mean +- sd) | {cells[0]} | {cells[1]} |")
    rows += _effects_table(res["metrics"].get("effects") or [])
    rows += _reconf_table(res["metrics"].get("reconfiguration") or {})
    rows += ablation_table(res["metrics"].get("ablation"))
    rows += _stills(res.get("sweep", ""))
    return rows


STILLS = ["crawler", "reconfiguration", "quadruped", "fault", "reactivated"]


def _stills(tag: str) -> list[str]:
    """One still per phase of the first learning trial (`make fig3-stills`)."""
    folder = results_root() / tag / "stills"
    shots = [n for n in STILLS if (folder / f"{n}.png").is_file()]
    if not shots:
        return []
    return ["", "One still per phase of learning trial 00 (`make fig3-stills`: the viewer on its log, "
            "`results/fig3/trials/learning/atron-crawler/00/run.lcmlog`):", "",
            " ".join(f"![{n}]({tag}/stills/{n}.png)" for n in shots)]


def _effects_table(effects: list) -> list[str]:
    if not effects:
        return []
    out = ["", "Transients, cm/s, mean [95 % interval] over trials: the 20 iterations before each event, the first "
           "5 and 10 after it minus those 20 (paired), and the recovery over the phase (its last 20 % minus the "
           "first 10 after the event, paired):", "",
           "| event | condition | n | 20 before | first 5 - before | first 10 - before | end of phase | recovery |",
           "|---|---|---|---|---|---|---|---|"]
    for e in effects:
        for label in ("learning", "random"):
            c = e.get(label)
            if not c:
                continue
            out.append(f"| {e['event']} (it. {e['iteration']}) | {label} | {c['n']} | {_ci(c['before_cms'], sign='')} | "
                       f"{_ci(c['d5_cms'])} | {_ci(c['d10_cms'])} | {_ci(c['late_cms'], sign='')} | {_ci(c['recovery_cms'])} |")
    return out


def ablation_table(ab: dict | None) -> list[str]:
    """The fault validated on a frozen gait (tools/reconf/ablation.py)."""
    if not ab:
        return []
    f = ab["fault"]
    out = ["", f"The fault validated before use (`{ab['command']}`): the Fig. 3 learning experiment cut at its fault "
           f"({ab['learn_iterations']} iterations, seeds 1-{ab['n']}); each module's greedy action from its learned Q "
           f"values (gaits {', '.join(ab['actions'])}: 0 HomeStop, 1 RightRotate, 2 LeftRotate, modules x1..x4 y1..y4); "
           f"then `build/bin/rc_frozen` runs the sequence ({ab['sequence']}, {ab['profile']}) and the frozen gait, "
           f"{ab['warmup']} iterations to settle and {ab['iterations']} measured, untouched and with one module held "
           f"at an angle as the fault holds it. Frozen gait {_ci(ab['frozen_cms'], sign='')} cm/s (the learning "
           f"runs' last 20 iterations: {_ci(ab['learning_cms'], sign='')}). Velocity lost when held, cm/s and "
           f"share of the frozen gait, mean [95 % interval] over the {ab['n']} gaits (paired); the experiment's fault "
           f"is {f['module']} at {f['angle_deg']:g} deg:", "",
           "| module | " + " | ".join(f"held at {a} deg" for a in sorted({r['angle_deg'] for r in ab['rows']}, key=float)) + " |",
           "|---|" + "---|" * len({r['angle_deg'] for r in ab["rows"]})]
    angles = sorted({r['angle_deg'] for r in ab['rows']}, key=float)
    for m in dict.fromkeys(r["module"] for r in ab["rows"]):
        cells = []
        for a in angles:
            r = next(x for x in ab["rows"] if x["module"] == m and x["angle_deg"] == a)
            s = r["loss_share"]
            share = f"{s['mean']:+.0%} [{s['lo']:+.0%}, {s['hi']:+.0%}]" if s.get("lo") is not None else "-"
            mark = "**" if (m == f["module"] and float(a) == float(f["angle_deg"])) else ""
            cells.append(f"{mark}{_ci(r['loss_cms'])} ({share}){mark}")
        out.append(f"| {m} | " + " | ".join(cells) + " |")
    return out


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
    """The paper's claims as (key, quantity, paper, value) for the
    previous/new table (compare.py)."""
    for c in comparisons(res):
        yield f"fig3.{_slug(c['quantity'][8:])}", c["quantity"], c["paper_text"], \
            f"{_ci({'mean': c['est'], 'lo': c['lo'], 'hi': c['hi']})} cm/s: {c['verdict']}"


def rebuild_section(root: Path, quick: bool) -> list[str]:
    """Fig. 3 with the motion (fig3) against the world rebuilt (fig3-rebuild),
    event by event and phase by phase, learning trials."""
    tag = "-quick" if quick else ""
    paths = [root / f"fig3{tag}" / "results.json", root / f"fig3-rebuild{tag}" / "results.json"]
    head = ["## Fig. 3: reconfiguration as motion against the world rebuilt", ""]
    if not all(p.is_file() for p in paths):
        return head + [f"Not both run (`make fig3 fig3-rebuild{' QUICK=1' if quick else ''}`).", ""]
    docs = [json.loads(x.read_text())["metrics"] for x in paths]
    motion, rebuild = [{p["phase"]: p for p in d["phases"]} for d in docs]
    out = head + ["Learning trials, cm/s (mean +- sd); the motion is the default (`make fig3`), the rebuilt world "
                  f"the option (`make fig3-rebuild`); both fault y3 at 90 deg.", "",
                  "| phase | motion, first 10 % | rebuilt, first 10 % | motion, last 20 % | rebuilt, last 20 % |",
                  "|---|---|---|---|---|"]
    for name in motion:
        a, b = motion[name].get("learning", {}), rebuild.get(name, {}).get("learning", {})
        out.append(f"| {name} | {ms_text(a.get('early_cms', {}), 2)} | {ms_text(b.get('early_cms', {}), 2)} | "
                   f"{ms_text(a.get('late_cms', {}), 2)} | {ms_text(b.get('late_cms', {}), 2)} |")
    eff = [{e["event"]: e for e in d.get("effects") or []} for d in docs]
    if eff[0] and eff[1]:
        out += ["", "Transients of the learning trials, cm/s, mean [95 % interval]: first 5 iterations after the "
                "event minus the 20 before (paired), and the recovery over the phase:", "",
                "| event | motion: first 5 - before | rebuilt: first 5 - before | motion: recovery | rebuilt: recovery |",
                "|---|---|---|---|---|"]
        for name in eff[0]:
            a, b = eff[0][name].get("learning", {}), eff[1].get(name, {}).get("learning", {})
            out.append(f"| {name} | {_ci(a.get('d5_cms'))} | {_ci(b.get('d5_cms'))} | {_ci(a.get('recovery_cms'))} | "
                       f"{_ci(b.get('recovery_cms'))} |")
    return out + [""]


def _band(ax, g: dict, label_tail="", ls="-"):
    """A group's windowed mean with its 95 % interval (Student t over the
    trials) as a band."""
    s = g["series"]
    if not s["n"]:
        return
    color, name = plots.STYLE.get(g["condition"], ("k", g["condition"]))
    m, sd = np.asarray(s["mean_cms"], float), np.asarray(s["std_cms"], float)
    n = s["n"]
    # series() gives the population sd over the trials; the interval wants the sample sd.
    h = st.t.ppf(0.975, n - 1) * sd * np.sqrt(n / (n - 1)) / np.sqrt(n) if n > 1 else np.zeros_like(m)
    ax.plot(s["t_min"], m, color=color, lw=1, ls=ls, label=f"{name}{label_tail} (n={n})")
    ax.fill_between(s["t_min"], m - h, m + h, color=color, alpha=0.18 if ls == "-" else 0.10, lw=0)


def fig3(res: dict):
    """Both paths (the motion, and the rebuilt world when its results are
    beside this sweep's) with 95 % bands, the events marked."""
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for g in res["groups"]:
        _band(ax, g)
    tag = res.get("sweep", "")
    other = results_root() / tag.replace("fig3", "fig3-rebuild", 1) / "results.json"
    if not tag.startswith("fig3-rebuild") and other.is_file():
        for g in json.loads(other.read_text())["groups"]:
            _band(ax, g, ", world rebuilt", ls=":")
    for ev in res["metrics"]["events"]:
        ax.axvline(ev["t_min"], color="k", ls="--", lw=0.8)
        ax.annotate(EVENT_NAMES.get(ev["what"], ev["what"]), (ev["t_min"], 1), xycoords=("data", "axes fraction"),
                    xytext=(3, -12), textcoords="offset points", fontsize=8)
    ax.set(xlabel="time (min)", ylabel="velocity (cm/s), mean and 95 % interval",
           title=plots.title(res, "Fig. 3: crawler -> quadruped, fault, reactivation"))
    ax.set_ylim(bottom=0)
    plots.per_iteration_axis(ax, res["groups"])
    ax.legend(loc="lower right", fontsize=7)
    ax.title.set_fontsize(9)
    return fig


FIGURES = {"fig3": fig3}
