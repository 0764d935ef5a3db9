name: atron-crawler-to-quadruped
robot: robots/atron-crawler.yaml
hold: [x1, x2]
steps:
  - {turn: {y1: 180, y2: 180, x3: 90, x4: -90, y3: 90, y4: 90}}
  - {connect_all: y4, expect: [[y4.2, y4.1]]}
  - {wait: 3}
target:
  connections:
    - [x1.2, y1.7]
    - [x2.4, x1.7]
    - [x2.6, x4.5]
    - [x3.4, x4.7]
    - [x3.6, x1.5]
    - [x4.2, y4.5]
    - [y2.6, x2.1]
    - [y3.4, x3.1]
    - [y4.2, y3.1]
  feet: [y1, y2, y3, y4]
