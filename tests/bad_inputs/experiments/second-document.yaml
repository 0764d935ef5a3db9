robot: ../../../robots/atron-crawler.yaml
fmu: ../../../build/fmus/atron_basic.fmu
---
iterations: 3
