fmu: ../../../build/fmus/atron_basic.fmu
