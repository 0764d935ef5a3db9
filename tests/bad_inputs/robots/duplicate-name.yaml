name: t
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
  - {name: a, type: atron, pos: [1, 0, -1], rot: [[z, 135]]}
