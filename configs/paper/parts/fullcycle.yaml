# FullCycle: the three attacks above at once, from the first step (ref §4.4).
attacks:
  - {type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}  # as observation.yaml
  - {type: reward, eps: 0.2, scope: episode}   # paper Eq. 8 per episode (the authors' oar script keeps r_max for the run)
