name: two
lattice: 0.08
modules:
  - {name: a, type: atron, pos: [0, 0, 0]}
---
name: other
