name: t
modules:
  - {name: a, type: mtran, pos: [0, 0, 0], pose: [10]}
