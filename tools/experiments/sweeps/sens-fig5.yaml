# Physics sensitivity (issue 27, results/REPORT.md "Sensitivity to the
# physics"): Fig. 5's millipede-3 learning under two named alternatives to
# the as-ran default (ussr-asran, results/fig5): USSR's 50 contacts per pair,
# and the realistic profile (no damping hack, real friction, dt 5 ms).
name: sens-fig5
title: "Physics sensitivity: millipede-3 learning under other profiles"
analysis: fig5
conditions:
  - {label: contacts50, experiment: tools/experiments/sens-m3-contacts50.yaml, robots: [robots/atron-millipede3.yaml], trials: 10}
  - {label: realistic, experiment: tools/experiments/sens-m3-realistic.yaml, robots: [robots/atron-millipede3.yaml], trials: 10}
quick: {trials: 2, iterations: 30}
