# The run whose log seeds the fuzz_lcm_log corpus: every channel appears
# (POSES, a link-fault event, a disconnect).
robot: ../../robots/atron-crawler.yaml
fmu: ../../build/fmus/atron_basic.fmu
iterations: 2
poses_every: 1.0
links: {loss: 0.2}
events:
  - {iteration: 1, disconnect: x2.4}
  - {iteration: 1, links: {reward_loss: 0.5}}
