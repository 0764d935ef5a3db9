# Physics sensitivity (issue 27, results/REPORT.md "Sensitivity to the
# physics"): Fig. 6's fall rates of the two walkers with the contacts found
# by a broad phase of bounding spheres instead of ODE's hash space: the same
# physics, the contacts in another order (for ATRON that order alone moved
# the Fig. 4 offset from 203 to 359 s). 10 trials each, a fixed count as in
# sens-fig6. Cost: as fig6's learning trials (34 s and 64 s of wall time
# each, results/fig6-falls.yaml's comment): about 17 min of one worker.
name: sens-fig6-spheres
title: "Physics sensitivity: Fig. 6 walkers, contacts by bounding spheres"
analysis: fig6
conditions:
  - label: learning
    experiment: tools/experiments/sens-fig6-spheres.yaml
    robots: [robots/mtran-mini-walker.yaml, robots/mtran-walker.yaml]
    trials: 10
quick: {trials: 2, iterations: 30}
