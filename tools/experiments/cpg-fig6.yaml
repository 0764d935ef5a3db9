# Issue 18, `make fig-cpg`: the CPG learners on the Fig. 6 robots (M-TRAN;
# the sweep gives the robot) at Fig. 6's trial length, 4800 iterations of
# T = 1.5 s (two hours), a fall ending the trial, as
# tools/experiments/fig6-learning.yaml.  Two oscillators per module sharing
# its reference phase, position driven within pose +- 30 deg (the gait tables'
# set-points; offsets pose +- 15 deg, issue 29), start offsets at the
# robot file's pose.
# - phase_every 5: PHASE words every 0.05 s (20 Hz, the ATRON's rate at its
#   0.05 s step) instead of every 0.01 s step, so that a two-hour trial's log
#   is about 300 MB rather than 1.4 GB; the coupling extrapolates a received
#   phase between words (controller_fmu/README.md).
name: cpg-fig6
robot: ../../robots/mtran-caterpillar.yaml
fmu: ../../build/fmus/mtran_cpg.fmu
profile: ussr-mtran-asran   # as fig6-learning.yaml, which it is compared with
period: 1.5
comm_step: 0.01
iterations: 4800
reward_distance: horizontal
poses_every: 0
stop_on_fall: authors   # as fig6-learning.yaml: the authors' fall test ends the trial
controller:
  strategy: 0
  eval_every: 5      # greedy evaluation: iterations k % 5 == 0 play the incumbent (issue 29)
  sigma: 0.08        # hill climbing's first step and 1/5-rule rate, frozen from make cpg-tune
  adapt: 0.2         # (results/cpg-tune/TUNING.md); SPSA's settings: tools/experiments/sweeps/cpg.yaml
  phase_every: 5
