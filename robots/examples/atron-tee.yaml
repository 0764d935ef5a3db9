# Written by: robots/gen_robots.py --new atron-tee --module x1:0,0,0:EW --module x2:1,0,-1:NS --module x3:1,0,1:SN --module y1:-1,-1,0:DU --link x1-x2 --link x1-x3 --link x1-y1
name: atron-tee
description: "4 atron modules (gen_robots.py --new)"
modules:
  - {name: x1, type: atron, pos: [0, 0, 0], rot: [[z, 45], [y, 90]]}
  - {name: x2, type: atron, pos: [1, 0, -1], rot: [[z, 135]]}
  - {name: x3, type: atron, pos: [1, 0, 1], rot: [[z, 135], [x, 180]]}
  - {name: y1, type: atron, pos: [-1, -1, 0], rot: [[z, 45], [x, -90]]}
connections:
  - [x1.7, x2.4]
  - [x1.5, x3.4]
  - [x1.2, y1.7]
