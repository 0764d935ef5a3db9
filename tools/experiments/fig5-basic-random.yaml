# The baseline of fig5-basic.yaml: random movement with the basic
# controller on the same snake.
# Paper V-C: "in the case of the snake robot the basic learning strategy
# fails to converge since the robot entangles itself, while this extended
# strategy converges to undulation style gaits". The basic strategy
# (Algorithm 1 without gait tables, atron_basic, as in Fig. 3 and Fig. 4)
# on the Fig. 5 snake, with Fig. 5's period and length; its learning
# parameters are Fig. 3's (epsilon 0.2, alpha 0.1).
name: fig5-basic-random
robot: ../../robots/atron-snake7-basic.yaml
fmu: ../../build/fmus/atron_basic.fmu
profile: ussr-asran   # USSR as the authors ran it (sim_host/README.md, "USSR as it ran")
period: 7.0
comm_step: 0.05
iterations: 520
reward_distance: horizontal
poses_every: 0
controller:
  alpha: 0.1
  epsilon: 0.2
  strategy: 2          # random movement (1 - epsilon = 0), the basic learner's baseline
