# Paper V-C, Fig. 5, random baseline: the robots of fig5-learning.yaml with
# every table entry drawing a uniformly random set-point each iteration
# (strategy 2, the paper's 1 - epsilon = 0). Other choices as there:
# Choices the paper leaves open:
# - trial length 520 iterations (3640 s, about 1 h): the paper's "even the most
#   complex gaits are typically learned within one hour", and the run length
#   of the authors' gait-table code (ussr-models.md section 4: "7x520 = 3640 s").
# - initial pose: every module at 0 deg (the robot files' default), the middle
#   of the +-90 deg range, so every set-point is reachable.
# - poses_every 0: small logs.
name: fig5-random
robot: robots/atron-millipede3.yaml
fmu: build/fmus/atron_gait_table.fmu
profile: ussr-asran   # USSR as the authors ran it (sim_host/README.md, "USSR as it ran")
period: 7.0
comm_step: 0.05
iterations: 520
reward_distance: horizontal
poses_every: 0
controller:
  alpha: 0.1
  epsilon: 0.04
  strategy: 2          # random movement (1 - epsilon = 0)
