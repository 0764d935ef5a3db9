robot: robots/atron-crawler.yaml
steps:
  - {wait: 1, expect: [[y4.2, y3.1]]}
target:
  connections:
    - [x1.2, y1.7]
