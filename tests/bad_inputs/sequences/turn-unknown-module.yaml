robot: robots/atron-crawler.yaml
steps:
  - {turn: {y1: 180, z9: 90}}
target:
  connections:
    - [x1.2, y1.7]
