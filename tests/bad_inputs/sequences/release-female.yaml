robot: robots/atron-crawler.yaml
steps:
  - {release: y3.1}
target:
  connections:
    - [x1.2, y1.7]
