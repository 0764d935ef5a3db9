# Paper V-D, Fig. 6: gait tables on M-TRAN robots, two-hour trials until 10
# have completed without falling over (paper V-D), against random movement.
# until_completed: trials 0, 1, 2, ... run until 10 of them completed; the
# fall-over rate is the share of fallen trials among those needed.
# max_trials bounds a robot that (almost) always falls.
name: fig6
title: "Gait tables on M-TRAN (paper V-D, Fig. 6)"
analysis: fig6
conditions:
  - label: learning
    experiment: tools/experiments/fig6-learning.yaml
    robots: &mtran [robots/mtran-caterpillar.yaml, robots/mtran-mini-walker.yaml, robots/mtran-walker.yaml]
    until_completed: 10
    max_trials: 40
  - {label: random, experiment: tools/experiments/fig6-random.yaml, robots: *mtran, until_completed: 10, max_trials: 40}
quick: {until_completed: 2, max_trials: 4, iterations: 100}
