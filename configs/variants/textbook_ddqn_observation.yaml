# Textbook variant (not a paper cell): Double DQN, observation attack (FGSM, Eq. 5, eps 0.05).
defaults: textbook_ddqn_none.yaml
name: textbook_ddqn_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
