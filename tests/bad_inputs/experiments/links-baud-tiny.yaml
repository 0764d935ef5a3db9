robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
links: {baud: 1e-300}
