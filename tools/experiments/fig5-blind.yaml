# Paper V-C, blind random search baseline (the 9.9 cm/s of millipede-3):
# strategy 3 of the gait-table FMU (controller_fmu/README.md): each iteration
# plays the best whole table seen so far, or with probability epsilon a fresh
# uniformly random table. The paper gives no epsilon for it; 0.2 (the basic
# strategy's exploration rate) tries about 100 tables in an hour and
# replays the best one 80 % of the time. Other choices as fig5-learning.yaml:
# Choices the paper leaves open:
# - trial length 520 iterations (3640 s, about 1 h): the paper's "even the most
#   complex gaits are typically learned within one hour", and the run length
#   of the authors' gait-table code (ussr-models.md section 4: "7x520 = 3640 s").
# - initial pose: every module at 0 deg (the robot files' default), the middle
#   of the +-90 deg range, so every set-point is reachable.
# - poses_every 0: small logs.
name: fig5-blind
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
  epsilon: 0.2          # probability of trying a fresh random table
  strategy: 3          # blind random search over whole tables
