robot: robots/atron-crawler.yaml
steps:
  - {connect_all: y4, expect: [[y3.0, y4.1]]}
target:
  connections:
    - [x1.2, y1.7]
