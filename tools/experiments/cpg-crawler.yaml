# Issue 18, `make fig-cpg` and `make fig-links`: the CPG learner on the ATRON
# crawler (endless joints: the oscillator drives the joint speed within
# +-1.047 rad/s, so a learned offset turns it round) for the crawler phase of
# Fig. 3, 250 iterations of T = 7 s (tools/experiments/crawler-learning.yaml).
name: cpg-crawler
robot: ../../robots/atron-crawler.yaml
fmu: ../../build/fmus/atron_cpg_continuous.fmu
profile: ussr-asran   # as the paper's experiments it is compared with (sim_host/README.md, "USSR as it ran")
period: 7.0
comm_step: 0.05
iterations: 250
reward_distance: horizontal
poses_every: 0
controller:
  strategy: 0
  eval_every: 5      # greedy evaluation: iterations k % 5 == 0 play the incumbent (issue 29)
  sigma: 0.08        # hill climbing's first step and 1/5-rule rate, frozen from make cpg-tune
  adapt: 0.2         # (results/cpg-tune/TUNING.md); SPSA's settings: tools/experiments/sweeps/cpg.yaml
links:
  loss: 0
  delay_steps: 0
  baud: 19200
  reward_loss: 0
