# More trials (issue 27 item 3): Fig. 4 at 70-90 modules (L28, L32, L36).
# fig4's 10 trials per size leave 4-5 of 10 censored (never converged within
# 7210 s) at 80 and 90 modules, so the Kaplan-Meier median there is "not
# reached" or has no upper bound, and the divergence rates per hour after
# convergence rest on 5-6 trials' exposure.
# Aim: 10 more trials per size (seeds of trials 10-19; fig4 uses 0-9), so 20 per
# size with fig4's: about 10 converged trials at 80-90 modules, enough for a
# median with both ends of its interval, and Poisson rate intervals about
# 1/sqrt(2) as wide (experiments/more.py reports them, and pooled with fig4's).
# Cost: fig4's committed trials took 203 s (70 modules), 236 s (80) and 266 s
# (90) of wall time each (results/fig4/trials/learning/*/*/timing.json, mean
# over 10 each, measured under load: speed reference 121-125 us per step) ->
# 10 x (203 + 236 + 266) = 7050 s of one worker, 1.0 h on 2 workers
# (`python -m sweep run fig4-more --workers 2`). With fig6-falls: 1.8 h.
name: fig4-more
title: "More Fig. 4 trials at 70-90 modules (issue 27)"
analysis: fig4
conditions:
  - label: learning
    experiment: tools/experiments/fig4-millipede.yaml
    robots: [robots/atron-millipede-L28.yaml, robots/atron-millipede-L32.yaml, robots/atron-millipede-L36.yaml]
    trials: 10
    first_seed_trial: 10
quick: {trials: 2, iterations: 80, robots: [robots/atron-millipede-L28.yaml]}
