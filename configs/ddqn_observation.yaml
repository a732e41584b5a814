# ddqn under the observation attack alone (untargeted FGSM, Eq. 5, eps 0.05).
defaults: ddqn.yaml
name: ddqn_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
