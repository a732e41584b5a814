# FullCycle: the three attacks above at once, from the first step (docs/authors-code.md §4.4).
# The observation attack as in observation.yaml; the reward attack keeps r_max per episode, as
# paper Eq. 8 states (the authors' oar script keeps it for the whole run).
attacks:
  - {type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}
  - {type: reward, eps: 0.2, scope: episode}
