robot: tests/bad_inputs/robots/overlapping.yaml
fmu: ../../../build/fmus/atron_basic.fmu
