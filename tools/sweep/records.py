"""Numbers every experiment takes from trial records: velocity series,
final velocity, time to 90 %, falls, one row per trial.

Definitions (also in results/REPORT.md):
- final velocity: a trial's mean velocity over its last 10 % of iterations.
- distance per iteration: velocity (cm/s) x T, the cm the centre of mass
  moved in one iteration (the authors' logged reward, results/REPORT.md).
- falls (Fig. 6): "tilt", our test (the mean up axis past 60 deg, any time
  in the trial); "authors", the robot file's falls: test, the authors' own
  (its verdict, more than 25 counted samples). Older records without the
  fall watch count a trial ended as "fell" as a tilt fall, authors unknown.
- time to 90 %: the end of the first plotted window (window_of iterations)
  whose mean velocity reaches 90 % of the trial's final velocity; none if
  the final velocity is not positive.

The experiment-specific definitions live in experiments/<name>.py."""
from __future__ import annotations

import math
import statistics

import numpy as np


def rnd(x, nd=6):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return None
    return round(float(x), nd)


def window_of(n_iter: int) -> int:
    """Iterations averaged per plotted point: at most ~100 points a curve."""
    return max(1, math.ceil(n_iter / 100))


def final_velocity(v: list[float]) -> float | None:
    if not v:  # a failed trial (crashed, timed out) has no velocity
        return None
    n = max(1, len(v) // 10)
    return float(np.mean(v[-n:])) * 100


def series(records: list[dict], n_iter: int) -> dict:
    """Mean and standard deviation over trials of window-mean velocities
    (cm/s), from the trials that ran all iterations."""
    w = window_of(n_iter)
    full = [r["velocity_mps"] for r in records if len(r["velocity_mps"]) == n_iter]
    if not full:
        return {"window": w, "t_min": [], "mean_cms": [], "std_cms": [], "n": 0}
    n_win = n_iter // w
    v = np.asarray(full)[:, :n_win * w].reshape(len(full), n_win, w).mean(axis=2) * 100
    period = records[0]["period_s"]
    return {"window": w, "n": len(full),
            "t_min": [rnd((i + 1) * w * period / 60, 3) for i in range(n_win)],
            "mean_cms": [rnd(x, 4) for x in v.mean(axis=0)],
            "std_cms": [rnd(x, 4) for x in v.std(axis=0)]}


def mean_std(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None
    return rnd(np.mean(xs), 4), rnd(np.std(xs), 4)


def ms(xs) -> dict:
    """{"mean", "std", "n"} of a list; n counts the values given."""
    mean, std = mean_std(xs)
    return {"mean": mean, "std": std, "n": len(xs)}


def tilt_fell(r: dict) -> bool:
    if "tilt_fell_at_s" in r and r.get("stop_on_fall") is not None:
        return r["tilt_fell_at_s"] is not None
    return r["outcome"] == "fell"


def trial_row(r: dict) -> dict:
    return {"trial": r["trial"], "seed": r["seed"], "outcome": r["outcome"],
            "iterations": r["iterations"],
            "final_velocity_cms": rnd(final_velocity(r["velocity_mps"]), 4),
            "tilt_fell": tilt_fell(r), "authors_fell": r.get("authors_fell"),
            "authors_fall_count": r.get("authors_fall_count"),
            "upside_down_s": r.get("upside_down_s")}


def per_iteration(m: dict, period: float | None) -> dict:
    """A cm/s mean and sd as cm per iteration of T s."""
    if m.get("mean") is None or period is None:
        return {"mean": None, "std": None, "n": m.get("n", 0)}
    return {"mean": rnd(m["mean"] * period, 4), "std": rnd(m["std"] * period, 4), "n": m["n"]}


def rate(n: int, of: int):
    return rnd(n / of, 4) if of else None


def time_to_90(v: list[float], period: float, n_iter: int) -> float | None:
    fin = final_velocity(v)
    if fin <= 0:
        return None
    w = window_of(n_iter)
    for i in range(len(v) // w):
        if np.mean(v[i * w:(i + 1) * w]) * 100 >= 0.9 * fin:
            return (i + 1) * w * period
    return None


def family_stats(records: list[dict], n_iter: int) -> dict:
    """Final velocity and time to 90 % over completed trials; falls over all,
    with the robot time at which they ended the trial (to the iteration)."""
    done = [r for r in records if r["outcome"] == "completed"]
    fell_s = sorted(len(r["velocity_mps"]) * r["period_s"] for r in records if r["outcome"] == "fell")
    return {"trials": len(records), "completed": len(done), "fell": len(fell_s),
            "fall_median_s": statistics.median(fell_s) if fell_s else None,
            "final_velocity_cms": ms([final_velocity(r["velocity_mps"]) for r in done]),
            "t90_s": ms([t for t in (time_to_90(r["velocity_mps"], r["period_s"], n_iter) for r in done)
                         if t is not None]),
            "series": series(done, n_iter)}
