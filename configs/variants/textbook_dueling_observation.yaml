# Textbook variant (not a paper cell): Dueling DQN, observation attack (FGSM, Eq. 5, eps 0.05).
defaults: textbook_dueling_none.yaml
name: textbook_dueling_observation
attacks:
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
