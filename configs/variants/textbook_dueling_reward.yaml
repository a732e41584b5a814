# Textbook variant (not a paper cell): Dueling DQN, reward attack (capping, Eq. 8, per episode).
defaults: textbook_dueling_none.yaml
name: textbook_dueling_reward
attacks:
  - {type: reward, eps: 0.2, scope: episode}
