robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
events:
  - {iteration: 3, reconfigure: ../../../robots/atron-snake7.yaml}
