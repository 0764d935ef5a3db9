robot: robots/atron-crawler.yaml
steps:
  - {turn: {y1: 0}}
target:
  connections:
    - [x1.2, y1.7]
