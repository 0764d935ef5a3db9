"""The robot as an SSP (`make ssp WITH_PHYSICS=1`) against sim_host, same
robot, controllers and seeds (docs/physics-fmu.md):

* sim_host: `sim_host --experiment tools/experiments/crawler-learning.yaml
  --seed S --iterations N`, its summary's velocity per iteration;
* fmpy.ssp: fmpy's simulate_ssp on the package (Jacobi stepping: every
  component on the previous step's values), the physics' reward per iteration;
* master/sim_host: physics_fmu.master in sim_host's order.

    PYTHONPATH=tools .venv/bin/python -m physics_fmu.agreement \\
        --ssp build/ssp/atron-crawler-physics.ssp --seeds 1 2 3 --iterations 250

writes one JSON per seed and way (OUT/<way>-<seed>.json: the velocities)
and prints the table: first and last tenth's mean velocity per seed and way,
and whether master/sim_host equals sim_host to the bit."""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy import stats

from physics_fmu import ROOT
from physics_fmu.master import run as run_master

EXPERIMENT = ROOT / "tools" / "experiments" / "crawler-learning.yaml"


def sim_host(seed: int, iterations: int, host: Path = ROOT / "build" / "bin" / "sim_host") -> list[float]:
    with tempfile.TemporaryDirectory(prefix="agree-") as d:
        subprocess.run([str(host), "--experiment", str(EXPERIMENT), "--seed", str(seed),
                        "--iterations", str(iterations), "--out", d, "--overwrite", "--quiet"],
                       check=True, capture_output=True)
        return json.loads((Path(d) / "summary.json").read_text())["velocity_mps"]


def fmpy_ssp(ssp: Path, seed: int, iterations: int, h: float = 0.05) -> list[float]:
    """fmpy.ssp's simulate_ssp, every controller's seed set to `seed`."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd
    ssd = read_ssd(str(ssp))
    ps = ParameterSet(name="initialValues")
    period = 7.0
    for c in ssd.system.elements:
        for p in c.parameterBindings[0].parameterValues[0].parameters:
            value = seed if p.name in ("seed", "team_seed") else p.value
            if c.name == "physics" and p.name == "period":
                period = float(p.value)
            ps.parameters.append(Parameter(name=f"{c.name}.{p.name}", type=p.type, value=value))
    r = simulate_ssp(str(ssp), stop_time=iterations * period - h / 2, step_size=h, parameter_set=ps)
    count, reward = r["physics.reward_count"], r["physics.reward"]
    ends = np.nonzero(np.diff(np.concatenate([[0], count])))[0]
    return [float(reward[i]) for i in ends]


def tenths(v: list[float]) -> tuple[float, float]:
    k = max(1, len(v) // 10)
    return float(np.mean(v[:k])), float(np.mean(v[-k:]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ssp", type=Path, default=ROOT / "build" / "ssp" / "atron-crawler-physics.ssp")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--iterations", type=int, default=250)
    ap.add_argument("--ways", nargs="+", default=["sim_host", "fmpy.ssp", "master-sim_host"])
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "physics-agreement")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    ways = {"sim_host": lambda s: sim_host(s, a.iterations),
            "fmpy.ssp": lambda s: fmpy_ssp(a.ssp, s, a.iterations),
            "master-sim_host": lambda s: run_master(a.ssp, a.iterations, s, "sim_host"),
            "master-jacobi": lambda s: run_master(a.ssp, a.iterations, s, "jacobi")}
    for seed in a.seeds:
        for way in a.ways:
            f = a.out / f"{way}-{seed}.json"
            if not f.is_file():
                f.write_text(json.dumps({"seed": seed, "way": way, "velocity_mps": ways[way](seed)}))
            v = json.loads(f.read_text())["velocity_mps"]
            first, last = tenths(v)
            same = ""
            ref = a.out / f"sim_host-{seed}.json"
            if way != "sim_host" and ref.is_file():
                same = " identical" if json.loads(ref.read_text())["velocity_mps"] == v else " differs"
            print(f"seed {seed} {way:16s} n {len(v):4d} first tenth {100 * first:6.3f} cm/s "
                  f"last tenth {100 * last:6.3f} cm/s{same}", flush=True)
    if {"sim_host", "fmpy.ssp"} <= set(a.ways):
        compare(a.out, a.seeds)
    return 0


def _interval(x: np.ndarray) -> str:
    """Mean and 95 % t-interval over the seeds, cm/s."""
    m = 100 * x.mean()
    if len(x) < 2:
        return f"{m:.3f}"
    half = 100 * stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return f"{m:.3f} [{m - half:.3f}, {m + half:.3f}]"


def compare(out: Path, seeds: list[int]) -> None:
    """sim_host against fmpy.ssp, paired by seed: the mean velocity over all
    iterations and over the last tenth, with 95 % t-intervals over the
    seeds; the rule: the difference's interval holds 0 -> no difference
    found at this n (not proof of agreement), else they differ."""
    load = {w: np.array([json.loads((out / f"{w}-{s}.json").read_text())["velocity_mps"]
                         for s in seeds]) for w in ("sim_host", "fmpy.ssp")}
    k = max(1, load["sim_host"].shape[1] // 10)
    for what, sl in (("all iterations", slice(None)), ("last tenth", slice(-k, None))):
        host, ssp = load["sim_host"][:, sl].mean(axis=1), load["fmpy.ssp"][:, sl].mean(axis=1)
        d = ssp - host
        half = stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else np.inf
        verdict = "no difference found" if abs(d.mean()) <= half else "differ"
        print(f"{what}: sim_host {_interval(host)} cm/s, fmpy.ssp {_interval(ssp)} cm/s, "
              f"fmpy.ssp - sim_host {_interval(d)} cm/s (n = {len(d)} seeds): {verdict}")


if __name__ == "__main__":
    sys.exit(main())
