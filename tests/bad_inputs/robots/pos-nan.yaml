name: t
modules:
  - {name: a, type: atron, pos: [0, 0, .nan]}
