# Random baseline of the M-TRAN gait tables (paper V-D, 1 - epsilon = 0):
# every joint draws -30, 0 or +30 deg from its pose for each 0.3 s row (a
# 1.5 s period of 5 rows), as fig6-random.yaml's controllers do.
name: random-setpoints
period: 0.3
seed: 1
entries:
  - {modules: "*", random_deg: [-30, 0, 30]}
