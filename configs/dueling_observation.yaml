# dueling under the observation attack alone (untargeted FGSM, Eq. 5, eps 0.05).
defaults: dueling.yaml
name: dueling_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
