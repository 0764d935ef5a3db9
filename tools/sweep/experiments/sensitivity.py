"""The headline numbers under the as-ran physics and named alternatives
(issue 27): millipede-3's distance per iteration (Fig. 5), the Fig. 4 slope
over 10-40 modules, and the Fig. 6 walkers' fall rates. Each variant is a
sweep of its own (tools/experiments/sweeps/sens-*.yaml, analysed as the
figure it varies), or an earlier run of the same code in git history (the
hash-space broad phase, commit HASH_RUN); fewer trials than the paper's are
allowed, and every number has its interval."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

from .. import stats
from . import fig4, fig5, fig6

SWEEPS = ["sens-fig5", "sens-fig4", "sens-fig6", "sens-fig6-spheres"]
# The last run of the ATRON sweeps with ODE's hash space (ussr-asran-hash):
# the same physics as ussr-asran, its contacts found in another order.
HASH_RUN = "5d64fe9"
SLOPE_UP_TO = 40


def _load(root: Path, tag: str) -> dict | None:
    p = root / tag / "results.json"
    return json.loads(p.read_text()) if p.is_file() else None


def _from_git(tag: str) -> dict | None:
    """results/<tag>/results.json at HASH_RUN, or None outside a checkout."""
    try:
        out = subprocess.run(["git", "show", f"{HASH_RUN}:results/{tag}/results.json"], cwd=Path(__file__).parent,
                             capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return json.loads(out)


def _m3(res, cond) -> dict | None:
    g = next((g for g in res["groups"] if g["robot"] == "atron-millipede3" and g["condition"] == cond), None) \
        if res else None
    if not g:
        return None
    return stats.mean_ci([t["final_velocity_cms"] * fig5.PERIOD_S for t in g["trials"] if t["outcome"] == "completed"])


def _slope(res) -> dict | None:
    if not res:
        return None
    groups = [g for g in res["groups"] if g["modules"] <= SLOPE_UP_TO]
    for g in groups:  # results.json before the censored analysis has no trial ends
        for p in g["per_trial"]:
            p.setdefault("end_s", p["hours"] * 3600)
    f = stats.bootstrap_fit(fig4._sizes(groups), n_boot=fig4.N_BOOT, seed=fig4.BOOT_SEED)
    return {"mean": f["slope"]["est"], "lo": f["slope"]["lo"], "hi": f["slope"]["hi"], "n": f["n"]} if f else None


def _falls(res, robot) -> dict | None:
    row = ((res or {}).get("metrics", {}).get("robots", {}).get(robot) or {}).get("learning")
    if not row or not row.get("trials_run"):
        return None
    w = stats.wilson(row["fell"], row["trials_run"])
    return {"mean": 100 * w["rate"], "lo": 100 * w["lo"], "hi": 100 * w["hi"], "n": row["trials_run"],
            "k": row["fell"]}


def rows(root: Path) -> list[dict]:
    """One row per headline number: the paper's value, and per variant ours
    with its interval and the verdict against the paper."""
    f4, f5, f6 = (_load(root, t) for t in ("fig4", "fig5", "fig6"))
    s5, s4, s6, s6s = (_load(root, t) for t in SWEEPS)
    h4, h5 = _from_git("fig4"), _from_git("fig5")
    out = [{"quantity": "Fig. 5: millipede-3 learning, cm per 7-s iteration", "paper": fig5.PAPER_MILLIPEDE3["learning"],
            "effect": None, "unit": "cm",
            "variants": {"ussr-asran (as ran)": _m3(f5, "learning"), f"ussr-asran-hash (git {HASH_RUN})": _m3(h5, "learning"),
                         "ussr-asran+contacts50": _m3(s5, "contacts50"), "realistic": _m3(s5, "realistic")}},
           {"quantity": f"Fig. 4: convergence time per module, fit over the converged trials, 10-{SLOPE_UP_TO} modules",
            "paper": fig4.PAPER_FIT[0], "effect": None, "unit": "s/module",
            "variants": {"ussr-asran (as ran)": _slope(f4), f"ussr-asran-hash (git {HASH_RUN})": _slope(h4),
                         "ussr-asran+contacts50": _slope(s4)}}]
    for robot in ("mtran-mini-walker", "mtran-walker"):
        out.append({"quantity": f"Fig. 6: {robot}, learning trials ended by a fall, %",
                    "paper": 100 * fig6.PAPER_FALL[robot], "effect": fig6.FALL_EFFECT, "unit": "%",
                    "variants": {"ussr-mtran-asran (as ran)": _falls(f6, robot),
                                 "ussr-mtran-asran+contacts50": _falls(s6, robot),
                                 "ussr-mtran-asran+spheres": _falls(s6s, robot)}})
    for r in out:
        for v in r["variants"].values():
            if v and v["lo"] is not None:
                v["verdict"] = stats.verdict(r["paper"], v["lo"], v["hi"], r["effect"])
    return out


def _cell(v, nd) -> str:
    if not v:
        return "not run"
    if v["lo"] is None:
        return f"{v['mean']:.{nd}f} (n {v['n']}, no interval)"
    return f"{v['mean']:.{nd}f} [{v['lo']:.{nd}f}, {v['hi']:.{nd}f}], n {v['n']}: **{v['verdict']}**"


def section(root: Path) -> list[str]:
    out = ["## Sensitivity to the physics", "",
           "The headline numbers under the as-ran profiles and named alternatives (sim_host/physics/profiles.yaml): "
           "`ussr-asran-hash` is the same physics with ODE's hash space finding the contacts in another order (its "
           f"trials are the ATRON sweeps at git {HASH_RUN}); `+contacts50` keeps USSR's 50 contacts per pair instead "
           "of 8; `+spheres` finds M-TRAN's contacts by ATRON's broad phase of bounding spheres (another order "
           "again); `realistic` drops USSR's quirks (no damping hack, real friction, dt 5 ms). Commands: `python -m "
           f"sweep run {' '.join(SWEEPS)}` (planned: 10 trials per variant, 5 per Fig. 4 size; n is what had run; "
           "a sweep stopped early keeps its finished trials). 95 % intervals and verdicts against the paper by the rule "
           "above (n: trials; for the fit, converged trials).", ""]
    for r in rows(root):
        nd = 0 if r["unit"] == "%" else 1
        out += [f"**{r['quantity']}** (paper {r['paper']:g}):", ""]
        out += [f"- {name}: {_cell(v, nd)}" for name, v in r["variants"].items()]
        verdicts = {v["verdict"] for v in r["variants"].values() if v and "verdict" in v}
        out += ["", "Every variant with an interval gives the same verdict." if len(verdicts) == 1 else
                f"The verdict depends on the physics ({', '.join(sorted(verdicts))}).", ""]
    return out
