# dqn under the observation attack alone (untargeted FGSM, Eq. 5, eps 0.05).
defaults: dqn.yaml
name: dqn_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
