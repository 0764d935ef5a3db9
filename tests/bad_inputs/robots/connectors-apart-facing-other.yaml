name: t
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
  - {name: b, type: atron, pos: [1, 0, -1], rot: [[z, 135]]}
connections:
  - [a.7, b.0]
