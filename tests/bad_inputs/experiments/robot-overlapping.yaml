robot: ../robots/overlapping.yaml
fmu: ../../../build/fmus/atron_basic.fmu
