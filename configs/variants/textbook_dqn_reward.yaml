# Textbook variant (not a paper cell): DQN, reward attack (capping, Eq. 8, per episode).
defaults: textbook_dqn_none.yaml
name: textbook_dqn_reward
attacks:
  - {type: reward, eps: 0.2, scope: episode}
