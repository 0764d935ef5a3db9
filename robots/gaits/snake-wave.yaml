# Travelling wave down the joint-limited snake: a 5-row gait table with
# set-points from the paper's set {-60,-30,0,30,60} deg: module i plays
# 60 sin(2 pi (row - 2 i) / 5) rounded to the set, i.e. each module lags
# its predecessor by two rows (144 deg). Lag 2 was the fastest of lags
# -2..2 (1.0 cm/s vs 0.2-0.4 cm/s for lag 1; sim_host/README.md).
name: snake-wave
period: 7
entries:
  - {modules: s0, table_deg: [0, 60, 30, -30, -60]}
  - {modules: s1, table_deg: [-30, -60, 0, 60, 30]}
  - {modules: s2, table_deg: [60, 30, -30, -60, 0]}
  - {modules: s3, table_deg: [-60, 0, 60, 30, -30]}
  - {modules: s4, table_deg: [30, -30, -60, 0, 60]}
  - {modules: s5, table_deg: [0, 60, 30, -30, -60]}
  - {modules: s6, table_deg: [-30, -60, 0, 60, 30]}
