name: t
modules:
  - {name: a, type: atrn, pos: [0, 0, 0]}
