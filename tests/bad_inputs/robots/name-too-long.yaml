name: t
modules:
  - {name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa, type: atron, pos: [0, 0, 0]}
