name: t
modules:
  - {name: a, type: atron, pos: 7}
