robot: ../../../robots/atron-snake7.yaml
fmu: ../../../build/fmus/atron_cpg_limited.fmu
controller: {lower: 1.0}
iterations: 2
