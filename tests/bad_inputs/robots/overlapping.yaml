name: t
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
  - {name: b, type: atron, pos: [0.5, 0, 0]}
