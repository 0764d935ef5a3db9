robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
events:
  - {iteration: 3, sequence: ../../../robots/sequences/crawler-to-quadruped.yaml, fault: x3}
