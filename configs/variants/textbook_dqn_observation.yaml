# Textbook variant (not a paper cell): DQN, observation attack (FGSM, Eq. 5, eps 0.05).
defaults: textbook_dqn_none.yaml
name: textbook_dqn_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
