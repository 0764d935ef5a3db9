robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
events:
  - {iteration: 1000000000000, fault: x3}
