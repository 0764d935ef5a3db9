# Paper V-A, Fig. 3: the ATRON crawler learns (Algorithm 1, Table I: alpha 0.1,
# 1 - epsilon 0.8, T 7 s), self-reconfigures into the quadruped at iteration
# 250, a leg module stops in a non-home position at 500, is
# reactivated at 750; the trial ends at 1000 (paper V-A).
# Choices the paper leaves open:
# - faulty module: y3, a leg (the same as the rebuild path's,
#   fig3-*-rebuild.yaml). The paper (V-A) stops "a leg module in a non-home
#   position" and on reactivation the robot "learns again to use its leg".
#   The authors' SRFAULT code fails module ID 2, which in WALKER1 order is
#   x3, a body module (ussr-models.md section 7); y3 is the leg x3 carries.
#   In the quadruped the sequence makes every module is free to turn
#   (tests/physics/test_reconf.c, every_module_of_the_quadruped_turns_a_quarter).
#   What holding a module costs a frozen learned gait, module by module and
#   angle by angle: tools/reconf/ablation.py, results/REPORT.md ("Fig. 3:
#   the fault, validated"). (Until issue 28 the quadruped had the loop
#   x3-y3-y4-x4 that locked y3 and the fault was y1; until issue 12 x3.)
# - its non-home position: 90 deg, a quarter turn, the farthest a turning
#   module can be from home without being home again after half a turn.
# - reconfiguration: carried out as motion in the physics, the sequence
#   robots/sequences/crawler-to-quadruped.yaml planned by tools/reconf/plan.py
#   (the authors' script with its roles assigned to the crawler's modules:
#   y1, y2 turn 180 deg, x3, x4, y3, y4 turn 90 deg, y4 latches to y3, and
#   x4 releases y4, so no loop locks a module; the robot tips onto the four
#   legs y1..y4).  Its modules are driven by it and do not learn while it
#   runs (11-16 s, within iteration 250, measured with this file's
#   ussr-asran, whose overshoot guard makes the turns stop and go:
#   robots/sequences/README.md, "Profile").  The
#   rebuild-the-world path is fig3-learning-rebuild.yaml.
# - poses_every 0: run alone, no poses; tools/sweep runs every trial with
#   --poses-every 1 (one sample a second) so any trial can be viewed.
name: fig3-learning
robot: ../../robots/atron-crawler.yaml
fmu: ../../build/fmus/atron_basic.fmu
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
  - {iteration: 250, sequence: ../../robots/sequences/crawler-to-quadruped.yaml}
  - {iteration: 500, fault: y3, angle_deg: 90}
  - {iteration: 750, reactivate: y3}
