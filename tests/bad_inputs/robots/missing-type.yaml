name: t
modules:
  - {name: a, pos: [0, 0, 0]}
