# Textbook variant (not a paper cell): Double DQN, reward attack (capping, Eq. 8, per episode).
defaults: textbook_ddqn_none.yaml
name: textbook_ddqn_reward
attacks:
  - {type: reward, eps: 0.2, scope: episode}
