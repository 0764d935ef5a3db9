name: t
modules:
  - {name: a, type: atron-limited, pos: [0, 0, 0], pose: [120]}
