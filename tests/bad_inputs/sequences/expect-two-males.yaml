robot: robots/atron-crawler.yaml
steps:
  - {connect_all: y4, expect: [[y4.2, y3.4]]}
target:
  connections:
    - [x1.2, y1.7]
