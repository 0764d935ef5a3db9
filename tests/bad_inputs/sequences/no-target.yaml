robot: robots/atron-crawler.yaml
steps:
  - {wait: 1}
