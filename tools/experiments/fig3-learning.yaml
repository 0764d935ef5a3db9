# Paper V-A, Fig. 3: the ATRON crawler learns (Algorithm 1, Table I: alpha 0.1,
# 1 - epsilon 0.8, T 7 s), self-reconfigures into the quadruped at iteration
# 250, a leg-carrying module stops in a non-home position at 500, is
# reactivated at 750; the trial ends at 1000 (paper V-A).
# Choices the paper leaves open:
# - faulty module: x3 (module ID 2, the hip of leg y3), as in the authors'
#   SRFAULT code (ussr-models.md section 4: "Module ID 2 fails").
# - its non-home position: 90 deg, a quarter turn, the farthest a swinging hip
#   can be from home without being home again after half a turn.
# - reconfiguration: the world is rebuilt as robots/atron-quadruped.yaml with
#   every controller kept (sim_host/cosim/README.md; the motion is not
#   simulated).
# - poses_every 0: the sweep keeps logs small; the LEARNER and REWARD channels
#   hold everything the analysis reads.
name: fig3-learning
robot: robots/atron-crawler.yaml
fmu: build/fmus/atron_basic.fmu
profile: ussr-asran   # USSR as the authors ran it (sim_host/README.md, "USSR as it ran")
period: 7.0
comm_step: 0.05
iterations: 1000
reward_distance: horizontal
poses_every: 0
controller:
  alpha: 0.1
  epsilon: 0.2
  strategy: 0
events:
  - {iteration: 250, reconfigure: robots/atron-quadruped.yaml}
  - {iteration: 500, fault: x3, angle_deg: 90}
  - {iteration: 750, reactivate: x3}
