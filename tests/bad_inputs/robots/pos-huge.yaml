name: t
modules:
  - {name: a, type: atron, pos: [1e300, 0, 0]}
