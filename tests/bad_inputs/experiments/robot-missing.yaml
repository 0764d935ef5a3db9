robot: ../../../robots/no-such-robot.yaml
fmu: ../../../build/fmus/atron_basic.fmu
