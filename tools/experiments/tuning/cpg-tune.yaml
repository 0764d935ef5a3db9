# Issue 29, `make cpg-tune`: the CPG learners' settings, tuned on the
# crawler and millipede-2 only (the robots the final sweeps never judge the
# learners by alone: every other robot of fig-cpg and fig-links is unseen).
# Each setting runs `seeds` trials of `iterations` on each robot with the
# experiment named for it; the learners' other settings are the FMU's
# defaults.  The score of a setting is its greedy (incumbent) velocity over
# the last `score_last` iterations, divided by the mean of that number over
# all settings of its family on the same robot (so both robots weigh the
# same), averaged over both robots; the best-scoring setting of each family
# is frozen into tools/experiments/cpg-{crawler,fig5,fig6}.yaml by hand
# and named in results/cpg-tune/TUNING.md.  Seeds 1001.. are used by no
# final trial (the sweeps' seeds derive from experiment, robot and trial).
iterations: 120
seeds: [1001, 1002]
score_last: 30
eval_every: 5
robots:
  robots/atron-crawler.yaml: tools/experiments/cpg-crawler.yaml
  robots/atron-millipede2.yaml: tools/experiments/cpg-fig5.yaml
settings:
  hill:
    - {sigma: 0.03, adapt: 0}
    - {sigma: 0.03, adapt: 0.2}
    - {sigma: 0.08, adapt: 0.2}
  spsa:
    - {sigma: 0.03, step: 0.01}
    - {sigma: 0.03, step: 0.03}
    - {sigma: 0.08, step: 0.03}
