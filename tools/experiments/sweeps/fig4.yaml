# Paper V-B, Fig. 4: the millipede with 4 to 36 legs in steps of 4, 10
# learning trials each (paper V-B). L legs = 5L/2 modules.
name: fig4
title: "Scalability: the millipede, 4 to 36 legs (paper V-B, Fig. 4)"
analysis: fig4
conditions:
  - label: learning
    experiment: tools/experiments/fig4-millipede.yaml
    robots: [robots/atron-millipede-L04.yaml, robots/atron-millipede-L08.yaml,
             robots/atron-millipede-L12.yaml, robots/atron-millipede-L16.yaml,
             robots/atron-millipede-L20.yaml, robots/atron-millipede-L24.yaml,
             robots/atron-millipede-L28.yaml, robots/atron-millipede-L32.yaml,
             robots/atron-millipede-L36.yaml]
    trials: 10
quick: {trials: 2, iterations: 40, robots: [robots/atron-millipede-L04.yaml, robots/atron-millipede-L08.yaml]}
