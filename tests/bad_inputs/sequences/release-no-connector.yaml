robot: robots/atron-crawler.yaml
steps:
  - {release: y3.9}
target:
  connections:
    - [x1.2, y1.7]
