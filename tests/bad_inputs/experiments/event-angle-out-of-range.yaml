robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
events:
  - {iteration: 3, fault: x3, angle_deg: 720}
