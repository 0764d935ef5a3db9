# Issue 18, `make fig-cpg`: the CPG learners on the Fig. 5 robots
# (joint-limited ATRON; the sweep gives the robot with --robot) at Fig. 5's
# trial length, 520 iterations of T = 7 s, so they compare with the paper's
# gait tables over the same robot time (tools/experiments/fig5-learning.yaml).
# One oscillator per module, position driven within pose +- 60 deg (the gait
# tables' set-points; offsets pose +- 30 deg, issue 29), one cycle per
# iteration (the FMU's defaults, controller_fmu/README.md); strategy 0 is
# hill climbing, the sweep sets 1 (SPSA) for its second condition.
name: cpg-fig5
robot: ../../robots/atron-millipede3.yaml
fmu: ../../build/fmus/atron_cpg_limited.fmu
profile: ussr-asran   # as the paper's experiments it is compared with (sim_host/README.md, "USSR as it ran")
period: 7.0
comm_step: 0.05
iterations: 520
reward_distance: horizontal
poses_every: 0
controller:
  strategy: 0
  eval_every: 5      # greedy evaluation: iterations k % 5 == 0 play the incumbent (issue 29)
  sigma: 0.08        # hill climbing's first step and 1/5-rule rate, frozen from make cpg-tune
  adapt: 0.2         # (results/cpg-tune/TUNING.md); SPSA's settings: tools/experiments/sweeps/cpg.yaml
