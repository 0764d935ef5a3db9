# More trials (issue 27 item 3): the Fig. 6 walkers' fall-over rates.
# fig6 (trials until 10 completed) gives the mini walker 5 falls in 15 trials
# (Wilson 95 % [15, 58] %) and the walker 4 in 14 ([12, 55] %): each interval is
# wider than the 20-point effect the report calls a difference
# (experiments/fig6.py FALL_EFFECT), so both verdicts read "cannot tell".
# Aim: 60 more learning trials per walker, a fixed number (no stopping rule),
# with the seeds of trials 40-99 (fig6's own trials use 0-39, so none repeats):
# at a fall share near 30 % a Wilson interval of about +-11 points, pooled with
# fig6's about +-10 (experiments/more.py reports both).
# Cost: the committed fig6 learning trials took 34 s (mini walker; a fall ends
# a trial early) and 64 s (walker) of wall time each (results/fig6/trials/*/
# timing.json, mean over 15 and 14 trials, measured under load: speed reference
# 117-120 us per step) -> 60 x (34 + 64) = 5880 s of one worker, 0.8 h on 2
# workers (`python -m sweep run fig6-falls --workers 2`).
name: fig6-falls
title: "More Fig. 6 walker trials: the fall-over rates (issue 27)"
analysis: fig6
conditions:
  - label: learning
    experiment: tools/experiments/fig6-learning.yaml
    robots: [robots/mtran-mini-walker.yaml, robots/mtran-walker.yaml]
    trials: 60
    first_seed_trial: 40
quick: {trials: 2, iterations: 200}
