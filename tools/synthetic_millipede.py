#!/usr/bin/env python3
"""Standalone learning run: N AtronBasic FMU instances on a synthetic millipede.

No physics: a small kinematic stand-in for the paper's millipede (Fig. 1(d))
that makes learning measurable in seconds.  Leg i sits on side s_i = +1
(even i) or -1 (odd i).  A leg contributes c_i = s_i * d_i, where d_i is
its action's direction (HomeStop 0, RightRotate -1, LeftRotate +1): legs
push forward only when they turn the right way for their side.  With
x = sum(c_i) / N the robot moves, in one iteration of T seconds,

    D = v0 * T * x * (1 + |x|) / 2  +  noise,   noise ~ N(0, (sigma * T)^2)

The factor (1 + |x|) / 2 couples the legs: a leg's push is worth more when
the others push with it (the robot is lifted and steadier).  The shared
reward is the distance |D| / T in m/s, as in the paper, so walking either
way counts and the legs must agree on a direction.

Convergence follows the paper: the time at which 85 % of the leg modules
have *learned* to contribute.  A learning leg has learned what it plays
when it does not explore, its greedy action argmax Q; the random policy
has nothing learned, so its legs are judged by the actions they play.  A
leg contributes when that action pushes in the direction most legs push;
the trial converges at the first iteration that starts SUSTAIN consecutive
iterations with at least 85 % of the legs contributing (a lucky moment of
the random policy is not learning).

The FMUs are stepped with one communication step per learning iteration:
each step is the iteration being played, and the reward for it is an input
of the next step, as a host would deliver it at the iteration's boundary.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmu_instances import ControllerFmu  # noqa: E402

V0 = 0.10      # m/s, all legs pushing: about an ATRON millipede's speed
SIGMA = 0.002  # m/s, noise of one iteration's measured speed
T = 7.0        # s, Table I
CONVERGED = 0.85
SUSTAIN = 10   # iterations
DIRECTION = {0: 0, 1: -1, 2: +1}
STRATEGIES = {"paper": 0, "ase": 1, "random": 2}


def sides(n: int) -> np.ndarray:
    return np.where(np.arange(n) % 2 == 0, 1, -1)


def contributions(actions, side) -> np.ndarray:
    return side * np.array([DIRECTION[a] for a in actions])


def reward_of(actions, side, rng) -> float:
    x = contributions(actions, side).mean()
    d = V0 * T * x * (1 + abs(x)) / 2 + rng.normal(0.0, SIGMA * T)
    return abs(d) / T


def contributing_fraction(actions, side) -> float:
    c = contributions(actions, side)
    direction = np.sign(c.sum())
    return float(np.mean(c == direction)) if direction != 0 else 0.0


Q_NAMES = tuple(f"q[{a + 1}]" for a in range(3))


def greedy_action(leg) -> int:
    """The action of the highest Q value, the first of equal ones (as
    np.argmax, without building an array for three numbers)."""
    q = leg.get_reals(Q_NAMES)
    return max(range(len(q)), key=q.__getitem__)


def converged_at(fractions) -> int | None:
    run = 0
    for k, f in enumerate(fractions):
        run = run + 1 if f >= CONVERGED else 0
        if run == SUSTAIN:
            return k - SUSTAIN + 1
    return None


def run_trial(fmu: ControllerFmu, n_legs: int, seed: int, iterations: int,
              strategy: str = "paper", alpha: float = 0.1, epsilon: float = 0.2,
              until_converged: bool = False) -> dict:
    """One trial; returns per-iteration rewards and contributing fractions.
    until_converged ends it at its convergence (converged_at is the same;
    the curves are then shorter), which is all a test of the time needs."""
    rng = np.random.default_rng([seed, n_legs])  # the robot's noise
    side = sides(n_legs)
    legs = [fmu.instance(f"leg{i}", module_id=i, seed=seed, alpha=alpha, epsilon=epsilon,
                         period=T, strategy=STRATEGIES[strategy], connectors=0)
            for i in range(n_legs)]
    rewards, fractions = [], []
    try:
        for k in range(iterations):
            for leg in legs:
                leg.step(T)
            played = [leg.get("action") for leg in legs]
            r = reward_of(played, side, rng)
            for leg in legs:
                leg.set("reward", r)
                leg.set("reward_count", k + 1)
            learned = played if strategy == "random" else [greedy_action(leg) for leg in legs]
            rewards.append(r)
            fractions.append(contributing_fraction(learned, side))
            if until_converged and converged_at(fractions[-SUSTAIN:]) == 0:
                break  # the first SUSTAIN-long run ends here: converged_at's rule
    finally:
        for leg in legs:
            leg.free()
    hit = converged_at(fractions)
    return {"n_legs": n_legs, "seed": seed, "strategy": strategy, "rewards": rewards,
            "fractions": fractions, "converged_at": hit}


def budget(n_legs: int) -> int:
    """Iterations allowed to converge: the stated bound the tests check."""
    return 150 + 70 * n_legs


def sweep(fmu_path: str, legs: list[int], trials: int, strategy: str, seed0: int = 1000,
          until_converged: bool = False) -> list[dict]:
    out = []
    with ControllerFmu(fmu_path) as fmu:
        for n in legs:
            for t in range(trials):
                out.append(run_trial(fmu, n, seed0 + t, budget(n), strategy, until_converged=until_converged))
    return out


def fit_line(xs, ys) -> tuple[float, float]:
    slope, intercept = np.polyfit(np.asarray(xs, float), np.asarray(ys, float), 1)
    return float(slope), float(intercept)


def summarise(results: list[dict]) -> dict:
    by_n = {}
    for r in results:
        by_n.setdefault(r["n_legs"], []).append(r["converged_at"])
    rows = []
    for n, hits in sorted(by_n.items()):
        ok = [h for h in hits if h is not None]
        rows.append({"n_legs": n, "trials": len(hits), "converged": len(ok), "budget": budget(n),
                     "mean_iterations": float(np.mean(ok)) if ok else None})
    return {"rows": rows}


def plot(results: list[dict], baseline: list[dict], path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ns = sorted({r["n_legs"] for r in results})
    cmap = plt.get_cmap("viridis")
    for j, n in enumerate(ns):
        runs = [r["fractions"] for r in results if r["n_legs"] == n]
        m = np.mean(np.array(runs), axis=0)
        ax1.plot(np.arange(len(m)) * T / 60, m, color=cmap(j / max(1, len(ns) - 1)), label=f"{n} legs")
    n_base = min(r["n_legs"] for r in baseline)
    runs = [r["fractions"] for r in baseline if r["n_legs"] == n_base]
    m = np.convolve(np.mean(np.array(runs), axis=0), np.ones(SUSTAIN) / SUSTAIN, "valid")
    ax1.plot((np.arange(len(m)) + SUSTAIN - 1) * T / 60, m, color="grey", lw=0.8,
             label=f"random, {n_base} legs ({SUSTAIN}-it. mean)")
    ax1.axhline(CONVERGED, ls="--", color="k", lw=0.8)
    ax1.set_xlabel("time (min)")
    ax1.set_ylabel("fraction of legs contributing (mean of trials)")
    ax1.legend(fontsize=7, ncol=2)
    rows = summarise(results)["rows"]
    xs = [row["n_legs"] for row in rows if row["mean_iterations"] is not None]
    ys = [row["mean_iterations"] * T for row in rows if row["mean_iterations"] is not None]
    err = []
    for n in xs:
        hits = [r["converged_at"] * T for r in results if r["n_legs"] == n and r["converged_at"] is not None]
        err.append(np.std(hits))
    ax2.errorbar(xs, ys, yerr=err, fmt="o", capsize=3)
    if len(xs) >= 2:
        a, b = fit_line(xs, ys)
        ax2.plot(xs, [a * x + b for x in xs], "k-", lw=0.8, label=f"fit: {a:.0f} s/leg + {b:.0f} s")
        ax2.legend()
    ax2.set_xlabel("number of leg modules")
    ax2.set_ylabel("convergence time (s)")
    fig.suptitle("AtronBasic FMUs on the synthetic millipede (no physics)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def print_curve(fmu_path: str, n_legs: int, seed: int, every: int = 25) -> dict:
    """One trial, printed as it learns: the main job's learning curve."""
    with ControllerFmu(fmu_path) as fmu:
        r = run_trial(fmu, n_legs, seed, budget(n_legs))
    print(f"synthetic millipede, {n_legs} AtronBasic FMU instances, seed {seed}, T = {T} s")
    print(f"{'iteration':>9} {'time':>8} {'speed cm/s':>11} {'legs learned':>13}")
    for k in range(0, len(r["rewards"]), every):
        w = slice(k, k + every)
        print(f"{k:>9} {k * T / 60:>6.1f} m {100 * np.mean(r['rewards'][w]):>11.2f} "
              f"{np.mean(r['fractions'][w]):>12.0%}")
    hit = r["converged_at"]
    print("converged at " + (f"iteration {hit} ({hit * T / 60:.1f} min)" if hit is not None
                             else f"no iteration within {budget(n_legs)}"))
    return r


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu", default="build/fmus/atron_basic.fmu")
    ap.add_argument("--legs", default="4,8,12,16,20,24,28,32,36",
                    help="comma-separated leg counts (default 4..36 in steps of 4)")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--out", default="build/synthetic", help="folder for the PNG and JSON")
    ap.add_argument("--curve", type=int, metavar="LEGS",
                    help="run one trial with LEGS legs and print its learning curve")
    ap.add_argument("--seed", type=int, default=1000, help="seed of the --curve trial")
    args = ap.parse_args(argv)
    if args.curve is not None:
        if args.curve < 1:
            ap.error("--curve needs a positive number of legs")
        print_curve(args.fmu, args.curve, args.seed)
        return 0
    try:
        legs = [int(x) for x in args.legs.split(",")]
    except ValueError:
        ap.error(f"--legs {args.legs!r}: expected comma-separated integers such as 4,8,12")
    if any(n < 1 for n in legs) or args.trials < 1:
        ap.error("--legs and --trials must be positive")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    t0 = time.time()
    print(f"synthetic millipede: {args.trials} trials per size, T = {T} s, "
          f"converged = {CONVERGED:.0%} of legs contributing")
    print(f"{'legs':>5} {'budget':>7} {'converged':>10} {'mean it.':>9} {'mean time':>10}")
    learned = []
    for n in legs:
        rs = sweep(args.fmu, [n], args.trials, "paper")
        learned += rs
        row = summarise(rs)["rows"][0]
        mi = row["mean_iterations"]
        print(f"{n:>5} {row['budget']:>7} {row['converged']:>6}/{row['trials']:<3} "
              f"{mi if mi is None else round(mi, 1)!s:>9} "
              f"{'-' if mi is None else f'{mi * T:.0f} s':>10}", flush=True)
    baseline = sweep(args.fmu, legs, args.trials, "random")
    rows = summarise(learned)["rows"]
    base_rows = summarise(baseline)["rows"]
    print("random policy: " + ", ".join(f"{r['n_legs']} legs {r['converged']}/{r['trials']}"
                                        for r in base_rows))
    pts = [(r["n_legs"], r["mean_iterations"] * T) for r in rows if r["mean_iterations"] is not None]
    fit = fit_line(*zip(*pts)) if len(pts) >= 2 else (math.nan, math.nan)
    print(f"least-squares fit: convergence time = {fit[0]:.1f} s per leg module + {fit[1]:.0f} s "
          f"(paper, on the physical millipede: 52 s per module + 182 s)")
    png = out / "synthetic_millipede.png"
    plot(learned, baseline, png)
    summary = {"T": T, "v0": V0, "sigma": SIGMA, "criterion": CONVERGED, "learning": rows,
               "random": base_rows, "fit_seconds_per_leg": fit[0], "fit_intercept_s": fit[1],
               "wall_time_s": round(time.time() - t0, 1)}
    tmp = out / "synthetic_millipede.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2))
    tmp.replace(out / "synthetic_millipede.json")
    print(f"wrote {png} and {out / 'synthetic_millipede.json'} in {summary['wall_time_s']} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
