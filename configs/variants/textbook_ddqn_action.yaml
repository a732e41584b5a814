# Textbook variant (not a paper cell): Double DQN, action attack (obstacles, Eq. 6-7).
defaults: textbook_ddqn_none.yaml
name: textbook_ddqn_action
attacks:
  - {type: action, lambda: 3, mu: 150, sigma: 60, d_min: 40, d_max: 300}
