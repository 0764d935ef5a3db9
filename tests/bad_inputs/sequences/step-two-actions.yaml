robot: robots/atron-crawler.yaml
steps:
  - {wait: 2, release: y4.2}
target:
  connections:
    - [x1.2, y1.7]
