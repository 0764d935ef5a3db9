# Issue 18, `make fig-links`: the paper's strategy and the CPG learner (hill
# climbing) when module-to-module links fail: message loss 0, 10, 30, 60,
# 90 % (no reward loss) and reward loss 10, 30 % (no message loss), on the
# crawler, millipede-3 and the walker, each at its figure's trial length
# (crawler 250 iterations as Fig. 3's crawler phase, millipede-3 520 as
# Fig. 5, walker 4800 as Fig. 6, a fall ending the trial).  5 trials per
# setting; the seeds depend on experiment, robot and trial only, so every
# loss level replays the same 5 seeds (common random numbers).
# Labels: <family>-<robot>-m<message loss %>-r<reward loss %>.
name: links
title: "Learning when the links fail: the paper's strategy and the CPG learner (issue 18)"
analysis: links
conditions:
  - {label: paper-crawler-m00-r00, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: paper-crawler-m10-r00, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: paper-crawler-m30-r00, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: paper-crawler-m60-r00, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: paper-crawler-m90-r00, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: paper-crawler-m00-r10, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: paper-crawler-m00-r30, experiment: tools/experiments/crawler-learning.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
  - {label: cpg-crawler-m00-r00, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: cpg-crawler-m10-r00, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: cpg-crawler-m30-r00, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: cpg-crawler-m60-r00, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: cpg-crawler-m90-r00, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: cpg-crawler-m00-r10, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: cpg-crawler-m00-r30, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
  - {label: paper-millipede3-m00-r00, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: paper-millipede3-m10-r00, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: paper-millipede3-m30-r00, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: paper-millipede3-m60-r00, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: paper-millipede3-m90-r00, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: paper-millipede3-m00-r10, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: paper-millipede3-m00-r30, experiment: tools/experiments/fig5-learning.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
  - {label: cpg-millipede3-m00-r00, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: cpg-millipede3-m10-r00, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: cpg-millipede3-m30-r00, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: cpg-millipede3-m60-r00, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: cpg-millipede3-m90-r00, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: cpg-millipede3-m00-r10, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: cpg-millipede3-m00-r30, experiment: tools/experiments/cpg-fig5.yaml, robots: [robots/atron-millipede3.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
  - {label: paper-walker-m00-r00, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: paper-walker-m10-r00, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: paper-walker-m30-r00, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: paper-walker-m60-r00, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: paper-walker-m90-r00, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: paper-walker-m00-r10, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: paper-walker-m00-r30, experiment: tools/experiments/fig6-learning.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
  - {label: cpg-walker-m00-r00, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0}}
  - {label: cpg-walker-m10-r00, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.1, reward_loss: 0}}
  - {label: cpg-walker-m30-r00, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.3, reward_loss: 0}}
  - {label: cpg-walker-m60-r00, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.6, reward_loss: 0}}
  - {label: cpg-walker-m90-r00, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0.9, reward_loss: 0}}
  - {label: cpg-walker-m00-r10, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.1}}
  - {label: cpg-walker-m00-r30, experiment: tools/experiments/cpg-fig6.yaml, robots: [robots/mtran-walker.yaml], trials: 5,
     links: {loss: 0, reward_loss: 0.3}}
quick: {trials: 2, iterations: 20}
