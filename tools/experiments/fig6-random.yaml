# Paper V-D, Fig. 6, random baseline: the robots of fig6-learning.yaml with
# every table entry drawing a uniformly random set-point each iteration
# (strategy 2, the paper's 1 - epsilon = 0). Other choices as there:
# Choices the paper leaves open:
# - trial length 4800 iterations = 7200 s: the paper's "two hour trials".
# - stop_on_fall: a robot that falls over ends its trial (outcome "fell"); the
#   sweep runs trials until 10 have completed, and the fall-over rate is the
#   fallen share of all trials it needed (paper: "censored away").
# - initial poses: the robot files' (robots/README.md): mini walker ring
#   (-45, +45) deg, walker ring (-30, +30) deg and legs 0, caterpillar 0,
#   from the normalised offsets of the authors' M-TRAN code.
# - comm_step 0.01 s: two physics steps of the ussr-mtran profile, the FMU's
#   default step for M-TRAN.
name: fig6-random
robot: robots/mtran-caterpillar.yaml
fmu: build/fmus/mtran_gait_table.fmu
profile: ussr-mtran-asran   # USSR as the authors ran it: quickstep with USSR's masses holds
                            # the walker's pose (sim_host/README.md, "USSR as it ran")
period: 1.5
comm_step: 0.01
iterations: 4800
reward_distance: horizontal
poses_every: 0
stop_on_fall: true
controller:
  alpha: 0.0333
  epsilon: 0.04
  strategy: 2          # random movement (1 - epsilon = 0)
