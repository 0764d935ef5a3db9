robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/no-such.fmu
