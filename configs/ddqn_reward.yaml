# ddqn under the reward attack alone (capping, Eq. 8; r_max reset every episode).
defaults: ddqn.yaml
name: ddqn_reward
attacks:
  - {type: reward, eps: 0.2, scope: episode}
