# Observation attack (paper Eq. 5): untargeted FGSM against the greedy action, eps 0.05.
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}  # ref §4.1: eps 0.05, no clip
