# Random baseline of the basic strategy (paper V-A/B, 1 - epsilon = 0): every
# module draws stop / cw / ccw uniformly every 7 s period.
name: random-actions
period: 7
seed: 1
entries:
  - {modules: "*", random: [stop, cw, ccw]}
