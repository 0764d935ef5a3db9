# One ATRON module, north towards -z (NS), twist k = 0: the picture of
# robots/README.md, "ATRON connectors".
name: atron-module-ns0
modules:
  - {name: a, type: atron, pos: [0, 0, 0], rot: [[z, 45]]}
