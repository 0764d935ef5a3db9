# Paper V-C, Fig. 5: gait tables on joint-limited ATRON robots, 10 learning
# trials each (the paper's "40 experimental trials"), against random
# movement and blind random search, 10 trials each.
name: fig5
title: "Gait tables on joint-limited ATRON (paper V-C, Fig. 5)"
analysis: fig5
conditions:
  - label: learning
    experiment: tools/experiments/fig5-learning.yaml
    robots: &atron_gt [robots/atron-snake7.yaml, robots/atron-millipede2.yaml,
                       robots/atron-millipede3.yaml, robots/atron-quadrupedal-gt.yaml]
    trials: 10
  - {label: random, experiment: tools/experiments/fig5-random.yaml, robots: *atron_gt, trials: 10}
  - {label: blind, experiment: tools/experiments/fig5-blind.yaml, robots: *atron_gt, trials: 10}
  # The paper's note that the basic strategy fails on the snake (it entangles
  # itself): Algorithm 1 without gait tables on the same chain of full-turn
  # ATRON modules, against random movement with the same controller.
  - {label: basic, experiment: tools/experiments/fig5-basic.yaml, robots: [robots/atron-snake7-basic.yaml], trials: 10}
  - {label: basic-random, experiment: tools/experiments/fig5-basic-random.yaml,
     robots: [robots/atron-snake7-basic.yaml], trials: 10}
quick: {trials: 2, iterations: 15}
