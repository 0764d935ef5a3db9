# Physics sensitivity (issue 27, results/REPORT.md "Sensitivity to the
# physics"): Fig. 6's fall rates of the two walkers under USSR's 50
# contacts per pair instead of the as-ran 8 (results/fig6), 10 trials each
# (a fixed count: the fall rate is falls / trials run, as in results/fig6).
name: sens-fig6
title: "Physics sensitivity: Fig. 6 walkers, 50 contacts per pair"
analysis: fig6
conditions:
  - label: learning
    experiment: tools/experiments/sens-fig6-contacts50.yaml
    robots: [robots/mtran-mini-walker.yaml, robots/mtran-walker.yaml]
    trials: 10
quick: {trials: 2, iterations: 30}
