# An FMU for another module type: atron_basic drives ATRON modules, the
# walker is made of M-TRAN modules.
robot: robots/mtran-walker.yaml
fmu: build/fmus/atron_basic.fmu
profile: ussr-mtran
period: 1.5
iterations: 2
