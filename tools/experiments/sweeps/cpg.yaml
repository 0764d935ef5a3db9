# Issue 18, `make fig-cpg`: the CPG family (hill climbing and SPSA) on the
# Fig. 5 robots, the Fig. 6 robots and the crawler, with the trial counts and
# lengths of those figures; the paper's strategy comes from the existing
# results of fig5, fig6 and fig3 (its crawler phase, the first 250
# iterations), cut to the same robot time.
# Issue 29: the learners' settings are frozen from `make cpg-tune` (crawler
# and millipede-2 only; results/cpg-tune/TUNING.md): hill climbing's in the
# experiment files, SPSA's (c = sigma 0.08, first steps 0.03; A 20 and 3
# calibration estimates are the FMU's defaults) here.
name: cpg
title: "CPG learners against the paper's strategy (issue 18)"
analysis: cpg
conditions:
  - label: hill-limited
    experiment: tools/experiments/cpg-fig5.yaml
    robots: &atron_gt [robots/atron-snake7.yaml, robots/atron-millipede2.yaml,
                       robots/atron-millipede3.yaml, robots/atron-quadrupedal-gt.yaml]
    trials: 10
  - {label: spsa-limited, experiment: tools/experiments/cpg-fig5.yaml, robots: *atron_gt, trials: 10,
     controller: {strategy: 1, sigma: 0.08, step: 0.03}}
  - label: hill-mtran
    experiment: tools/experiments/cpg-fig6.yaml
    robots: &mtran [robots/mtran-caterpillar.yaml, robots/mtran-mini-walker.yaml, robots/mtran-walker.yaml]
    until_completed: 10
    max_trials: 40
  - {label: spsa-mtran, experiment: tools/experiments/cpg-fig6.yaml, robots: *mtran, until_completed: 10,
     max_trials: 40, controller: {strategy: 1, sigma: 0.08, step: 0.03}}
  - {label: hill-continuous, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 10}
  - {label: spsa-continuous, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml],
     trials: 10, controller: {strategy: 1, sigma: 0.08, step: 0.03}}
quick: {trials: 2, until_completed: 2, max_trials: 4, iterations: 30}
