# Observation attack (paper Eq. 5): untargeted FGSM against the greedy action, eps 0.05.
# loss cross_entropy: Eq. 5's L(F(x), y) with y the greedy action (the authors' code uses -max Q,
# docs/authors-code.md §4.1: loss: neg_max_q); eps 0.05 and no clipping: §4.1 too.
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}
