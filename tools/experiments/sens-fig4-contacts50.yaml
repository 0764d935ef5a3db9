# Physics sensitivity (issue 27): fig4-millipede.yaml with another profile; only name and
# profile differ. Its own notes follow.
# Paper V-B, Fig. 4: the scalable millipede (4..36 legs; the sweep gives the
# robot with --robot) learning with Algorithm 1, Table I: alpha 0.1,
# 1 - epsilon 0.8, T 7 s.
# Choices the paper leaves open:
# - trial length 1030 iterations (7210 s, 2 h): the length of the authors'
#   older ATRON learning runs (ussr-models.md section 4: "7x1030 s"), and
#   1.5 times the 4862 s that the paper's fit (52 s/module + 182 s) predicts
#   for the largest robot (90 modules), so every size has time to converge
#   and then to diverge.
# - convergence and divergence are computed from the LEARNER channel by
#   tools/sweep/experiments/fig4.py (definitions in results/REPORT.md).
# - poses_every 0: run alone, no poses; tools/sweep runs every trial with
#   --poses-every 1 (one sample a second) so any trial can be viewed.
name: sens-fig4-contacts50
robot: ../../robots/atron-millipede-L04.yaml
fmu: ../../build/fmus/atron_basic.fmu
profile: ussr-asran+contacts50   # sensitivity: the as-ran default is ussr-asran (fig4-millipede.yaml)
period: 7.0
comm_step: 0.05
iterations: 1030
reward_distance: horizontal
poses_every: 0
controller:
  alpha: 0.1
  epsilon: 0.2
  strategy: 0
