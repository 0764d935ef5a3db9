# Physics sensitivity (issue 27, results/REPORT.md "Sensitivity to the
# physics"): Fig. 4's convergence time over 10-40 modules under USSR's 50
# contacts per pair instead of the as-ran 8 (results/fig4), 5 trials per
# size (the cost: one size-40 trial is ~110 s on this machine).
name: sens-fig4
title: "Physics sensitivity: Fig. 4, 10-40 modules, 50 contacts per pair"
analysis: fig4
conditions:
  - label: contacts50
    experiment: tools/experiments/sens-fig4-contacts50.yaml
    robots: [robots/atron-millipede-L04.yaml, robots/atron-millipede-L08.yaml,
             robots/atron-millipede-L12.yaml, robots/atron-millipede-L16.yaml]
    trials: 5
quick: {trials: 2, iterations: 30, robots: [robots/atron-millipede-L04.yaml, robots/atron-millipede-L08.yaml]}
