# Paper V-A, Fig. 3: self-reconfiguration and faults. 10 learning trials and
# 10 trials of the same robot moving randomly (paper V-A).
name: fig3
title: "Self-reconfiguration and faults (paper V-A, Fig. 3)"
analysis: fig3
conditions:
  - {label: learning, experiment: tools/experiments/fig3-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 10}
  - {label: random, experiment: tools/experiments/fig3-random.yaml, robots: [robots/atron-crawler.yaml], trials: 10}
# QUICK: events scale with the iterations (250/500/750 of 1000 -> 10/20/30 of 40).
quick: {trials: 2, iterations: 40}
