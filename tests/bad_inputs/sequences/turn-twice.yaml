robot: robots/atron-crawler.yaml
steps:
  - {turn: {y1: 90, y1: 90}}
target:
  connections:
    - [x1.2, y1.7]
