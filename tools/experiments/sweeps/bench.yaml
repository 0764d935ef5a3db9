# `make bench` (tools/sweep/bench.py): sweep throughput with 1 and 2 workers.
# 8 short millipede-3 gait-table trials, long enough (~3 s each) that Dask's
# per-task overhead is small against the simulation.
name: bench
title: "Sweep throughput benchmark"
analysis: fig5
conditions:
  - {label: learning, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 8}
quick: {iterations: 60}
