# Fig. 3 with the rebuild-the-world reconfiguration (the option kept beside
# the default motion, sweeps/fig3.yaml): the report compares the two.
name: fig3-rebuild
title: "Self-reconfiguration and faults, world rebuilt instead of the motion (paper V-A, Fig. 3)"
analysis: fig3
conditions:
  - {label: learning, experiment: tools/experiments/fig3-learning-rebuild.yaml, robots: [robots/atron-crawler.yaml], trials: 10}
  - {label: random, experiment: tools/experiments/fig3-random-rebuild.yaml, robots: [robots/atron-crawler.yaml], trials: 10}
# QUICK: events scale with the iterations (250/500/750 of 1000 -> 10/20/30 of 40).
quick: {trials: 2, iterations: 40}
