robot: robots/atron-crawler.yaml
steps:
  - {spin: y4}
target:
  connections:
    - [x1.2, y1.7]
