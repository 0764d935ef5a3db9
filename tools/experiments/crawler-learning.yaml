# The main job's trial: the ATRON crawler (paper Fig. 1(a)) learning to move
# with the basic strategy and the parameters of the paper's Table I.
name: crawler-learning
robot: robots/atron-crawler.yaml
fmu: build/fmus/atron_basic.fmu
profile: ussr-asran   # USSR as the authors ran it (sim_host/README.md, "USSR as it ran")
period: 7.0          # T, s (Table I)
comm_step: 0.05      # s: 5 physics steps of the ussr profile's 0.01 s
iterations: 250      # 29 minutes of robot time: the paper's crawler phase (V-A)
reward_distance: horizontal
poses_every: 0.5
controller:
  alpha: 0.1         # Table I
  epsilon: 0.2       # Table I gives 1 - epsilon = 0.8
  strategy: 0        # the paper's Algorithm 1
links:
  loss: 0
  delay_steps: 0
  baud: 19200        # ATRON IR links
  reward_loss: 0
