robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
iterations: 10
events:
  - {iteration: 5, fault: x3}
  - {iteration: 11, reactivate: x3}
