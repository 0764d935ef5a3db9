"""`make bench`: sweep throughput on 1 and on 2 local workers (the same
trials, fresh folders, cluster start-up excluded), and the full
reproduction's wall time estimated from the measured trials in results/."""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from . import report, runner
from . import spec as sp


def _timed(n_workers: int, trials: int) -> float:
    from dask.distributed import Client
    sweep = sp.load("bench", quick=True)
    sweep.conditions[0].trials = trials
    with tempfile.TemporaryDirectory(prefix="sweep-bench-") as tmp, \
            runner.local_cluster(n_workers) as cluster, Client(cluster) as client:
        t0 = time.monotonic()
        runner.run([sweep], Path(tmp), client=client, keep_logs=False)
        return time.monotonic() - t0


def main(trials: int) -> int:
    one = _timed(1, trials)
    two = _timed(2, trials)
    print(f"sweep throughput, {trials} millipede-3 trials of 60 iterations:")
    print(f"  1 worker : {one:6.2f} s  {trials / one:.3f} trials/s")
    print(f"  2 workers: {two:6.2f} s  {trials / two:.3f} trials/s")
    print(f"  speed-up : {one / two:.2f}x (target >= 1.8x on 2 cores)")
    print("full reproduction (`make reproduce`), estimated from the trials measured in results/:")
    for line in report.estimate(sp.results_root(), 2, report.reference_here(2)) + ["", report.last_full_run(sp.results_root())]:
        print("  " + line)
    return 0
