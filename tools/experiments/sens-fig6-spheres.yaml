# Physics sensitivity (issue 27): fig6-learning.yaml with another profile; only name and
# profile differ. Its own notes follow.
# Paper V-D, Fig. 6: gait-table learning on M-TRAN robots (caterpillar, mini
# walker, walker; the sweep gives the robot with --robot), Table I:
# alpha 0.0333, 1 - epsilon 0.96, T 1.5 s; 5 rows per actuator, set-points
# {-30, 0, 30} deg (the FMU's defaults, paper IV-C).
# Choices the paper leaves open:
# - trial length 4800 iterations = 7200 s: the paper's "two hour trials".
# - stop_on_fall: authors: a trial ends as the authors' did, when the robot
#   file's falls: test (MTRANLearningSimulation.java:84-104: walker o1 below
#   5 cm, mini walker x1 banked past 0, sampled every 0.5 s) has counted more
#   than 25 (outcome "fell"); the caterpillar has no test and never ends so.
#   Our tilt test (mean up axis past 60 deg) watches too and is recorded
#   (summary.json tilt_fell_at_s), not stopping. The sweep runs trials until
#   10 have completed; the fall-over rate is the fallen share of all trials it
#   needed (paper: "censored away"), for each test. The walker's test needs
#   USSR's M-TRAN pose convention: with it the resting walker holds o1's
#   first block at 16.5 cm; with the earlier parallel-block poses it lay at
#   3.2 cm and 7 of 8 quick walker trials "fell" after 13 s.
# - initial poses: the robot files' (robots/README.md): mini walker ring
#   (-45, +45) deg, walker ring (-30, +30) deg and legs 0, caterpillar 0,
#   from the normalised offsets of the authors' M-TRAN code.
# - comm_step 0.01 s: two physics steps of the ussr-mtran profile, the FMU's
#   default step for M-TRAN.
name: sens-fig6-spheres
robot: ../../robots/mtran-caterpillar.yaml
fmu: ../../build/fmus/mtran_gait_table.fmu
profile: ussr-mtran-asran+spheres   # sensitivity: the as-ran default is ussr-mtran-asran
period: 1.5
comm_step: 0.01
iterations: 4800
reward_distance: horizontal
poses_every: 0
stop_on_fall: authors
controller:
  alpha: 0.0333
  epsilon: 0.04
  strategy: 0
