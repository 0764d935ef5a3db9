"""results/REPORT.md from the sweeps' results files: the paper's numbers,
the measured ones and the difference, how far each sweep got, timings, and
an estimate of the full reproduction's wall time on this machine."""
from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
from pathlib import Path

from . import compare, experiments, spec as sp, stats
from .experiments import fig3, fig5, more, sensitivity
from .text import ms as _ms

NAMES = list(experiments.PAPER)
CHOICES = """\
| setting the paper leaves open | chosen | why |
|---|---|---|
| Fig. 3 faulty module and its position | leg y3 held at 90 deg, on both paths | the paper stops "a leg module"; the authors' SRFAULT code fails ID 2, in WALKER1 order x3, the body module that carries y3; held on a frozen learned gait, y3 at 90 deg is the only leg and angle whose cost has an interval above 0 (20 % [9, 30]; the table above); a quarter turn is far from home (tools/experiments/fig3-learning.yaml) |
| physics | `ussr-asran` (ATRON), `ussr-mtran-asran` (M-TRAN): USSR as the authors ran it, its quirks included, but 8 contacts per pair instead of 50; ATRON's contacts found by a broad phase of bounding spheres (`ussr-asran-hash`, with ODE's hash space, finds the same contacts in another order) | closest to the authors' simulator; the 50 contacts changed no measured velocity beyond its noise and cost 1.1-1.3x; the spheres are 1.25x faster per ATRON step, and rerun with them 68 of the 72 ATRON sweep comparisons (group means) stayed within 2 standard errors of the hash space's, about what chance gives (sim_host/README.md, "USSR as it ran", "Contacts per pair", "The sphere broad phase") |
| Fig. 3 self-reconfiguration | carried out as motion: `robots/sequences/crawler-to-quadruped.yaml` (y1, y2 turn 180 deg, x3, x4, y3, y4 90 deg, y4 latches to y3, x4 lets go of y4: eight free modules), its modules driven by it and not learning meanwhile; `make fig3-rebuild` rebuilds the world as `robots/atron-quadruped.yaml` instead | the authors' script with its roles assigned to the crawler's modules, 5 of 6 kept, plus the one release that opens the loop its latch closes (tools/reconf/plan.py); their own module order forms no connection; the shapes it reaches ranked in robots/sequences/README.md |
| Fig. 4 trial length | 1030 iterations (7210 s) | the authors' older ATRON runs (7 x 1030 s); 1.5 x the paper fit's 4862 s for 90 modules |
| Fig. 4 contributing leg | its greedy action (unique largest Q) is the rotation of the best-known gait for its side, for the better of the two walking directions | the paper's "learned to contribute"; the played action also carries 20 % exploration |
| Fig. 4 convergence | first iteration with >= 85 % of legs contributing | paper V-B |
| Fig. 4 divergence | after convergence, contributing legs fall below 50 %; counted again only after returning to 85 % | "a major drop": half the legs lost |
| Fig. 5 trial length | 520 iterations (3640 s) | "typically learned within one hour"; the authors' 7 x 520 s runs |
| Fig. 5 blind random search | **ours**: best whole table replayed, a fresh random table with probability 0.2 | no parameter in the paper, none in the authors' code (below); the basic strategy's exploration rate |
| units | every velocity in cm/s and cm per iteration (x T) | the paper's "cm/sec" is most likely the authors' distance per iteration ("Units" below) |
| Fig. 5/6 velocity after learning | mean over the last 10 % of iterations | the paper gives no window |
| Fig. 6 trial length, falls | 4800 iterations (7200 s); the authors' fall test ends the trial; trials run until 10 completed | "two hour trials", "censored away" |
| Fig. 6 fall, the authors' test | walker: module o1 (ID 6) below 5 cm; mini walker: x1 (ID 0) banked past 0; sampled every 0.5 s; fallen after more than 25 counts; caterpillar: none (robot files, `falls:`) | `MTRANLearningSimulation.java:84-104` |
| Fig. 6 fall, our tilt test | the robot's mass-weighted mean up axis tilted more than 60 deg from the built pose; recorded, not ending the trial | a reared head or lifted leg is no fall, a robot on its side is (sim_host/README.md) |
| upside down (every robot) | the robot's best-fit rotation since the build turns its up axis past 120 deg for 3 s; time and episodes recorded, never ending a trial | sim_host/cosim/README.md, "Falls" |
| M-TRAN joint CFM | 1e-4, as USSR (`ussr-mtran`, on the exact solver, has 1e-3) | with USSR's masses quickstep holds the rings without the softening (sim_host/README.md, "Closed loops", "USSR as it ran") |
| exploding | a body over 20 m/s or 200 rad/s for 0.05 s; shorter spikes are counted glitches | ODE's exact solver spins an M-TRAN block for a step or two and recovers (sim_host/README.md, "Solver glitches") |
| initial poses | robot files: ATRON 0 deg, mini walker (-45, 45), walker ring (-30, 30) | the authors' M-TRAN offsets (robots/README.md) |
| seeds | sha256(experiment name / robot / trial) mod 2^31-1, + 1 | same on every machine; recorded per trial |
"""


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def timings(folder: Path) -> dict:
    runs = [json.loads(p.read_text()) for p in sorted(folder.glob("trials/*/*/*/timing.json"))
            if (p.parent / "trial.json").is_file()]
    versions: dict[str, int] = {}
    for r in runs:
        v = r.get("sim_host", "not recorded")
        versions[v] = versions.get(v, 0) + 1
    sessions = []
    if (folder / "sessions.json").is_file():
        sessions = json.loads((folder / "sessions.json").read_text())
    return {"trial_s": sum(r["wall_s"] for r in runs), "trials": len(runs), "versions": versions,
            "elapsed_s": sum(s["elapsed_s"] for s in sessions), "sessions": sessions}


def _killed(sessions: list[dict]) -> str:
    """Sessions whose record was never closed: the process was killed."""
    n = sum(1 for s in sessions if s.get("state") == "running")
    return (f"; {n} of them ended without closing their record (killed), so their time counts up "
            f"to their last finished trial" if n else "")


def _versions(versions: dict[str, int]) -> str:
    """Which sim_host builds made the trials, most trials first."""
    return ", ".join(f"{v} ({n})" for v, n in sorted(versions.items(), key=lambda kv: (-kv[1], kv[0])))


def _failed(res: dict) -> list[str]:
    """The trials that crashed or timed out (tools/sweep/trial.py), each with why."""
    rows = [f"- {g['condition']} / {g['robot']} trial {f['trial']}: {f['outcome']}: {f['reason']}"
            for g in res["groups"] for f in g.get("failed_trials", [])]
    if not rows:
        return []
    return ["", f"Failed trials ({len(rows)}; counted as run, not in the velocities; "
            "`python -m sweep run ... --rerun-failed` runs them again):", ""] + rows


def _status(res: dict) -> str:
    n_failed = sum(len(g.get("failed_trials", [])) for g in res["groups"])
    if res["complete"] and n_failed:
        return f"complete: {res['trials_done']} trials, {n_failed} of them failed (crashed or timed out)"
    if res["complete"]:
        return f"complete: {res['trials_done']} trials"
    wanted = sum(g["trials_wanted"] for g in res["groups"])
    return (f"**PARTIAL**: {res['trials_done']} trials done; groups complete "
            f"{sum(g['complete'] for g in res['groups'])} of {len(res['groups'])} (at least {wanted} trials wanted)")


def _num(x, unit=""):
    if x is None:
        return "-"
    nd = 0 if abs(x) >= 100 else 1 if abs(x) >= 10 else 2
    return f"{x:.{nd}f}{unit}"


def comparisons_table(exp, res: dict) -> list[str]:
    """The experiment's comparisons with the paper (rows_table)."""
    return rows_table(exp.comparisons(res) if hasattr(exp, "comparisons") else [])


def rows_table(rows: list[dict]) -> list[str]:
    """Comparisons with the paper (stats.comparison), each with our 95 %
    interval and its verdict by the one rule (stats.RULE)."""
    if not rows:
        return []
    out = ["Comparisons with the paper (95 % intervals; verdict by the rule in \"How a comparison is judged\"):", "",
           "| quantity | paper | ours [95 % interval] | effect in question | n | verdict | how |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        u = f" {r['unit']}" if r["unit"] else ""
        effect = (f"which side of {r['null']:g}" if r["claim"] in ("drop", "rise") else _num(r["effect"], u))
        out.append(f"| {r['quantity']} | {r['paper_text']}{u if r['claim'] is None else ''} | {_num(r['est'])} "
                   f"[{_num(r['lo'])}, {_num(r['hi'])}]{u} | {effect} | {r['n'] if r['n'] is not None else '-'} | "
                   f"**{r['verdict']}** | {r['how']} |")
    return out + [""]


def _groups_table(res: dict) -> list[str]:
    out = ["| condition | robot | trials done / wanted | outcomes | final velocity (cm/s) | per iteration (cm) | "
           "trials upside down |", "|---|---|---|---|---|---|---|"]
    for g in res["groups"]:
        oc = {}
        for t in g["trials"]:
            oc[t["outcome"]] = oc.get(t["outcome"], 0) + 1
        wanted = f"{g['trials_wanted']} completed" if g["dynamic"] else str(g["trials_wanted"])
        out.append(f"| {g['condition']} | {g['robot']} | {g['trials_done']} / {wanted} | "
                   f"{', '.join(f'{k} {v}' for k, v in sorted(oc.items()))} | {_ms(g['final_velocity_cms'], 2)} | "
                   f"{_ms(g.get('final_distance_cm_per_iteration'), 1)} | {g.get('upside_down_trials', 'not recorded')} |")
    return out


def reference_here(workers: int, rounds: int = 3) -> float | None:
    """This machine's speed now, under the load the trials ran under: each
    round runs one reference per worker at once, as a sweep's workers
    measure theirs (trial.reference_us_per_step); the median of all runs,
    since a trial's own reference is one such sample, not the best of
    several."""
    from . import trial
    runs = []
    for _ in range(rounds):
        procs = [subprocess.Popen(trial.reference_command(), cwd=trial.ROOT, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True) for _ in range(workers)]
        runs += [trial.parse_us_per_step(p.communicate()[0]) for p in procs]
    runs = [r for r in runs if r]
    return statistics.median(runs) if runs else None


def _trial_wall(p: Path, ref: float | None, seen: dict) -> float:
    """A trial's wall time, scaled to this machine's speed (ref, us per
    reference step) by the trial's own reference (trial.reference_record);
    as measured if it has none (counted in seen)."""
    t = json.loads(p.read_text())
    theirs = (t.get("reference") or {}).get("us_per_step")
    if ref and theirs:
        seen["normalised"] += 1
        return t["wall_s"] * ref / theirs
    seen["raw"] += 1
    return t["wall_s"]


def _workers(s: dict) -> str:
    return f"{s['workers']} workers" if isinstance(s["workers"], int) else str(s["workers"])


def _sessions_of_the_trials(root: Path) -> dict[str, dict] | None:
    """The sessions that ran the trials the four sweeps hold now: per sweep,
    its latest sessions with new trials until these add up to the trials it
    holds; keyed by start, so a session that ran several sweeps together is
    one. None where a sweep is missing or its records fall short."""
    run = {}
    for name in NAMES:
        res, path = root / name / "results.json", root / name / "sessions.json"
        if not res.is_file() or not path.is_file():
            return None
        held, ran = json.loads(res.read_text())["trials_done"], 0
        for s in sorted(json.loads(path.read_text()), key=lambda s: s["started_utc"], reverse=True):
            if ran >= held:
                break
            if s["new_trials"]:
                run[s["started_utc"]] = s
                ran += s["new_trials"]
        if ran < held:
            return None
    return run


def last_full_run(root: Path) -> str:
    """The wall time of the latest session that ran all four sweeps together
    (`make reproduce`) if it ran every trial they hold; else the sum of the
    sessions that did (_sessions_of_the_trials), named; else a resumption
    or nothing, said so. From the sweeps' sessions.json."""
    sessions, held = {}, 0
    for name in NAMES:
        path = root / name / "sessions.json"
        if (root / name / "results.json").is_file():
            held += json.loads((root / name / "results.json").read_text())["trials_done"]
        for s in json.loads(path.read_text()) if path.is_file() else []:
            if set(NAMES) <= set(s.get("sweeps_run_together", [])):
                sessions.setdefault(s["started_utc"], []).append(s)
    last = sessions[max(sessions)] if sessions else []
    ran = sum(s["new_trials"] for s in last)
    if last and ran >= held:
        return (f"Wall time of the last full run, started {max(sessions)} on {_workers(last[0])}: "
                f"{last[0]['elapsed_s'] / 3600:.2f} h.")
    parts = _sessions_of_the_trials(root)
    if parts:
        listed = "; ".join(f"{'+'.join(s['sweeps_run_together'])} {s['elapsed_s']:.0f} s, started {k} on {_workers(s)}"
                           for k, s in sorted(parts.items()))
        return (f"Wall time of the last full run: no one session ran all four sweeps; the {len(parts)} sessions "
                f"that ran the {held} trials they hold took {sum(s['elapsed_s'] for s in parts.values()) / 3600:.2f} h "
                f"together ({listed}).")
    if last:
        return (f"Wall time of the last `make reproduce` session ({ran} of the {held} trials; a resumption, "
                f"not a full run), started {max(sessions)} on {_workers(last[0])}: {last[0]['elapsed_s'] / 3600:.2f} h.")
    return ("Wall time of the last full run: not recorded (no session ran all four sweeps together, and the "
            "sessions on record do not account for every trial held).")


def estimate(root: Path, workers: int, ref: float | None = None) -> list[str]:
    """Full-reproduction wall time from measured per-trial times: each
    group's mean, or, where a group has no trial yet, its cost (module x
    steps) at the sweep's measured seconds per unit of cost.  Trial times
    are first scaled to this machine by the speed reference (ref, us per
    step of trial.REFERENCE measured here) against the one recorded with the
    trial (_trial_wall)."""
    from .runner import groups_of
    rows, total = [], 0.0
    rate_all = []
    per = {}
    seen = {"normalised": 0, "raw": 0}
    for name in NAMES:
        sweep = sp.load(name, quick=False)
        gs = groups_of(sweep, root, keep_logs=True)
        per[name] = gs
        for g in gs:
            for t in g.records:
                p = g.folder(root, t) / "timing.json"
                if p.is_file():
                    rate_all.append(_trial_wall(p, ref, {"normalised": 0, "raw": 0}) / g.cost)
    rate = sum(rate_all) / len(rate_all) if rate_all else None
    for name, gs in per.items():
        secs, measured = 0.0, 0
        for g in gs:
            walls = [_trial_wall(g.folder(root, t) / "timing.json", ref, seen)
                     for t in g.records if (g.folder(root, t) / "timing.json").is_file()]
            n = g.cond.trials
            if g.dynamic:
                fall = sum(r["outcome"] != "completed" for r in g.records.values()) / max(1, len(g.records))
                n = g.cond.until_completed / max(0.1, 1 - fall)
            per_trial = sum(walls) / len(walls) if walls else (rate * g.cost if rate else None)
            measured += len(walls)
            if per_trial is None:
                return ["no trial measured yet: no estimate"]
            secs += n * per_trial
        total += secs
        rows.append(f"| {name} | {secs / 3600:.2f} h | {secs / workers / 3600:.2f} h | {measured} |")
    return (["| sweep | trial time (one worker) | wall time on %d workers | trials measured |" % workers,
             "|---|---|---|---|"] + rows +
            [f"| all | {total / 3600:.2f} h | **{total / workers / 3600:.2f} h** | |", "",
             _normalised_note(ref, seen, workers)])


def _normalised_note(ref: float | None, seen: dict, workers: int) -> str:
    from .trial import REFERENCE
    robot, profile, steps = REFERENCE
    what = f"`sim_host --bench-step {robot} --profile {profile} --steps {steps}`"
    if not ref:
        return f"Trial times as measured: the speed reference {what} could not be measured here."
    return (f"Speed reference {what}: {ref:.1f} us per step on this machine now (median of 3 rounds "
            f"of {workers} runs at once, the load under which {workers} workers measure their own). "
            f"{seen['normalised']} trial times are scaled to it by their own reference (measured before each trial; "
            f"for trials before 2026-12-21, before their worker's first); "
            f"{seen['raw']} trials ran before sessions recorded a reference and count as measured.")


def extra_sections(root: Path, quick: bool) -> list[str]:
    """Issue 18's sweeps, beyond the paper: each marked complete, PARTIAL,
    QUICK or not run, like the paper's."""
    out = ["# Beyond the paper: CPG learners, and learning when the links fail (issue 18)", ""]
    for name, target in experiments.EXTRA_TARGETS.items():
        tag = f"{name}-quick" if quick else name
        path = root / tag / "results.json"
        cmd = f"make {target}{' QUICK=1' if quick else ''}"
        if not path.is_file():
            out += [f"## {name}", "", f"Not run {'yet' if quick else 'in full yet'} (`{cmd}`).", ""]
            smoke = root / f"{name}-quick" / "results.json"
            if not quick and smoke.is_file():
                res = json.loads(smoke.read_text())
                out += [f"**QUICK smoke test only** (`make {target} QUICK=1`, {res['trials_done']} trials, "
                        "reduced trials and iterations; its files are not committed): it shows the sweep "
                        "runs end to end. These numbers are not a result.", ""] + experiments.ALL[name].table(res) + [""]
            continue
        res = json.loads(path.read_text())
        t = timings(root / tag)
        mark = " **QUICK: reduced trials and iterations, a smoke test, not a result.**" if quick else ""
        out += [f"## {res['title']}", "", f"Status: {_status(res)}.{mark} Command: `{cmd}`. Trial time "
                f"{t['trial_s']:.0f} s over {t['trials']} trials (sum of per-trial wall times); code of the "
                f"trials: {_versions(t['versions'])}.", ""]
        out += experiments.ALL[name].table(res) + [""]
        figs = sorted(p.name for p in (root / tag).glob("*.png"))
        out += ["Figures: " + ", ".join(f"[{f}]({tag}/{f})" for f in figs), ""]
    return out


def write(root: Path, quick: bool, workers: int = 2) -> Path:
    tags = [f"{n}-quick" if quick else n for n in NAMES]
    out = ["# Reproduction of the paper's experiments: results", ""]
    if quick:
        out += ["**QUICK RUN**: reduced trials, iterations and robots (`QUICK=1`). These numbers are a "
                "smoke test, not a reproduction of the paper.", ""]
    out += [f"Generated by `make report{' QUICK=1' if quick else ''}` (tools/sweep/report.py) from "
            f"`{root.name}/<sweep>/results.json`. Machine: {machine()}.", ""]
    state = []
    for name, tag in zip(NAMES, tags):
        path = root / tag / "results.json"
        if not path.is_file():
            state.append(f"{name}: not run")
            continue
        res = json.loads(path.read_text())
        state.append(f"{name}: {'complete' if res['complete'] else 'PARTIAL'}, {res['trials_done']} trials")
    whole = "complete" if all(": complete" in x for x in state) else "**PARTIAL**"
    out += [f"Overall: {whole} ({'; '.join(state)}). Trial times were measured on a 2-core machine "
            "shared with other jobs.", "", "## How a comparison is judged", "", stats.RULE, ""]
    for name, tag in zip(NAMES, tags):
        path = root / tag / "results.json"
        cmd = f"make {name}{' QUICK=1' if quick else ''}"
        if not path.is_file():
            out += [f"## {name}", "", f"Not run yet (`{cmd}`).", ""]
            continue
        res = json.loads(path.read_text())
        t = timings(root / tag)
        out += [f"## {res['title']}", "", f"Status: {_status(res)}. Command: `{cmd}` (niced, on a local Dask cluster). "
                f"Trial time {t['trial_s']:.0f} s over {t['trials']} trials (sum of per-trial wall times); "
                f"wall time of the {len(t['sessions'])} session(s) that ran it: {t['elapsed_s']:.0f} s "
                f"(a session that ran several sweeps together counts for each){_killed(t['sessions'])}. "
                f"Code of the trials "
                f"(`sim_host --version`): {_versions(t['versions'])}.", ""]
        exp = experiments.ALL[name]
        out += exp.table(res) + [""] + comparisons_table(exp, res) + _groups_table(res) + _failed(res)
        if hasattr(exp, "gaits") and not quick:
            out += [""] + exp.gaits(root / tag)
        figs = sorted(p.name for p in (root / tag).glob("*.png"))
        out += ["", "Figures: " + ", ".join(f"[{f}]({tag}/{f})" for f in figs), ""]
    out += fig5.units(root, quick) + [fig5.blind_note(), ""] + compare.table(root, quick)
    out += fig3.rebuild_section(root, quick)
    if not quick:
        out += sensitivity.section(root)
        out += more.section(root) + rows_table(more.fall_rows(root)) + more.convergence_table(root)
    out += extra_sections(root, quick)
    if not quick:
        out += (["## Estimated wall time of the full reproduction", ""] + estimate(root, workers, reference_here(workers))
                + ["", last_full_run(root), ""])
    out += ["## Choices where the paper is silent", "", CHOICES]
    notes = root / "DISCUSSION.md"
    if notes.is_file() and not quick:
        out += [notes.read_text()]
    path = root / ("REPORT-quick.md" if quick else "REPORT.md")
    path.write_text("\n".join(out) + "\n")
    return path
