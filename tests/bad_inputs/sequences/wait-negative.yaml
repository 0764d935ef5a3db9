robot: robots/atron-crawler.yaml
steps:
  - {wait: -1}
target:
  connections:
    - [x1.2, y1.7]
