# A physics profile for another module type: ussr-mtran-asran is made for
# M-TRAN robots (dt 5 ms, M-TRAN friction and masses), the crawler is ATRON.
robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
profile: ussr-mtran-asran
period: 7.0
iterations: 2
