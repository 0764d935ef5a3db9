# Physics sensitivity (issue 27): fig5-learning.yaml with another profile; only name and
# profile differ. Its own notes follow.
# Paper V-C, Fig. 5: gait-table learning on joint-limited ATRON robots
# (snake, millipede-2, millipede-3, quadrupedal; the sweep gives the robot
# with --robot), Table I: alpha 0.1, 1 - epsilon 0.96, T 7 s; 5 rows, set-points
# {-60, -30, 0, 30, 60} deg (the FMU's defaults, paper IV-C).
# Choices the paper leaves open:
# - trial length 520 iterations (3640 s, about 1 h): the paper's "even the most
#   complex gaits are typically learned within one hour", and the run length
#   of the authors' gait-table code (ussr-models.md section 4: "7x520 = 3640 s").
# - initial pose: every module at 0 deg (the robot files' default), the middle
#   of the +-90 deg range, so every set-point is reachable.
# - poses_every 0: run alone, no poses; tools/sweep runs every trial with
#   --poses-every 1 (one sample a second) so any trial can be viewed.
name: sens-m3-realistic
robot: ../../robots/atron-millipede3.yaml
fmu: ../../build/fmus/atron_gait_table.fmu
profile: realistic   # sensitivity: the as-ran default is ussr-asran (fig5-learning.yaml)
period: 7.0
comm_step: 0.05
iterations: 520
reward_distance: horizontal
poses_every: 0
controller:
  alpha: 0.1
  epsilon: 0.04
  strategy: 0
