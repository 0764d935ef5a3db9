robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
iterations: 10
events:
  - {iteration: 3, sequence: ../../../robots/sequences/crawler-to-quadruped.yaml}
  - {iteration: 3, reconfigure: ../../../robots/atron-quadruped.yaml}
