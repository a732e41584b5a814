# ddqn under the action attack alone (lane-restriction obstacles, Eq. 6-7).
defaults: ddqn.yaml
name: ddqn_action
attacks:
  - {type: action, lambda: 3, mu: 150, sigma: 60, d_min: 40, d_max: 300}
