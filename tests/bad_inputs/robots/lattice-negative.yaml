lattice: -0.08
name: t
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
