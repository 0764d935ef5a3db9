robot: robots/atron-crawler.yaml
steps:
  - {wait: 1}
target:
  feet: [y1]
