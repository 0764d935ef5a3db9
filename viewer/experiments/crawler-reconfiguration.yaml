# The log of the reconfiguration video (`make video-reconf`): the crawler
# learns for one iteration, then carries out the planned self-reconfiguration
# (robots/sequences/crawler-to-quadruped.yaml, about 11.6 s from t = 7 s) and
# learns on as the quadruped; poses every 0.05 s so the turns and the latch
# show smoothly.
name: crawler-reconfiguration
robot: ../../robots/atron-crawler.yaml
fmu: ../../build/fmus/atron_basic.fmu
profile: ussr
period: 7.0
comm_step: 0.05
iterations: 4
poses_every: 0.05
controller:
  alpha: 0.1
  epsilon: 0.2
  strategy: 0
events:
  - {iteration: 1, sequence: ../../robots/sequences/crawler-to-quadruped.yaml}
