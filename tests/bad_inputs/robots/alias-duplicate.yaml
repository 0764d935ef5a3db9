name: t
modules:
  - &m {name: a, type: atron, pos: [0, 0, 0]}
  - *m
