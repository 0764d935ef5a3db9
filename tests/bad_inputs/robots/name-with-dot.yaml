name: t
modules:
  - {name: a.b, type: atron, pos: [0, 0, 0]}
