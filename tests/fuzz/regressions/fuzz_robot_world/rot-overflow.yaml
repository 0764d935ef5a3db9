# 1e308 deg times pi overflows to inf: a NaN rotation that ODE asserts on.
name: rot-overflow
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 1e308], [y, 90]]}
