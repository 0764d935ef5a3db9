robot: robots/atron-crawler.yaml
steps:
  - {release: y3}
target:
  connections:
    - [x1.2, y1.7]
