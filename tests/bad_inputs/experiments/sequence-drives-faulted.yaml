robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
iterations: 10
events:
  - {iteration: 2, fault: x1}
  - {iteration: 3, sequence: ../../../robots/sequences/crawler-to-quadruped.yaml}
