# dqn under the reward attack alone (capping, Eq. 8; r_max reset every episode).
defaults: dqn.yaml
name: dqn_reward
attacks:
  - {type: reward, eps: 0.2, scope: episode}
