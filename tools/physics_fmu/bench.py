"""`make bench`: the physics FMU's cost per physics step against sim_host's
on the same robot, in one run.  Both hold the robot's pose after settling
(sim_host --bench-step; the FMU's start commands are the pose), the same
physics steps; CPU time, so a loaded machine's waits for a core do not
count, but its caches and memory bandwidth still do: read the ratio, not
the microseconds; the median of the runs' ratios and the ratio of the
fastest runs (the least disturbed) are printed.  The FMU is driven from
Python (fmpy), so each doStep's call costs are in its number; h = 1 s shows
the FMU's own cost.

    python tools/physics_fmu/bench.py [--robot atron-crawler] [--steps 20000] [--repeat 9]"""
from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from physics_fmu import ROOT, PhysicsFmu, fmu_path  # noqa: E402


def host_us(robot: str, steps: int) -> float:
    out = subprocess.run([str(ROOT / "build" / "bin" / "sim_host"), "--bench-step",
                          str(ROOT / "robots" / f"{robot}.yaml"), "--steps", str(steps)],
                         check=True, capture_output=True, text=True).stdout
    return float(re.search(r"cpu_us_per_step ([0-9.]+)", out).group(1))


def fmu_us(fmu: PhysicsFmu, steps: int, h: float, dt: float = 0.01) -> float:
    p = fmu.instance("bench")
    n = round(steps * dt / h)
    c0 = time.process_time()
    for _ in range(n):
        p.step(h)
    us = (time.process_time() - c0) * 1e6 / (n * round(h / dt))
    p.free()
    return us


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default="atron-crawler")
    ap.add_argument("--steps", type=int, default=20000)  # shorter runs scatter by +-30 %
    ap.add_argument("--repeat", type=int, default=9)
    a = ap.parse_args(argv)
    fmu = PhysicsFmu(fmu_path(a.robot))
    ratios, ratios_1s, best = [], [], {"host": [], "0.05": [], "1": []}
    for r in range(a.repeat):
        host = host_us(a.robot, a.steps)
        f05, f1 = fmu_us(fmu, a.steps, 0.05), fmu_us(fmu, a.steps, 1.0)
        ratios.append(f05 / host)
        ratios_1s.append(f1 / host)
        best["host"].append(host), best["0.05"].append(f05), best["1"].append(f1)
        print(f"physics-fmu {a.robot} run {r + 1}: sim_host {host:.1f} cpu us/step, FMU h=0.05 "
              f"{f05:.1f} ({f05 / host:.3f}x), h=1 {f1:.1f} ({f1 / host:.3f}x)", flush=True)
    fmu.close()
    load = os.getloadavg()[0]
    print(f"physics-fmu {a.robot}: FMU/sim_host cost per physics step, median of {a.repeat}: "
          f"{statistics.median(ratios):.3f}x at h = 0.05 s, {statistics.median(ratios_1s):.3f}x at "
          f"h = 1 s; fastest runs' ratio {min(best['0.05']) / min(best['host']):.3f}x, "
          f"{min(best['1']) / min(best['host']):.3f}x (load average {load:.1f}"
          f"{': measured under load' if load > 1.5 else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
