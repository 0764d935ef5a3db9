robot: ../../../robots/atron-crawler.yaml
fmu: ../../../robots/atron-crawler.yaml
