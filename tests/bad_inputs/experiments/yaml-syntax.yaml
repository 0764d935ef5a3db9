robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
iterations: 5
period: 7
comm_step: [0.05
