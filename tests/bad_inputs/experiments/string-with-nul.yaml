robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
name: "crawler\0x"
