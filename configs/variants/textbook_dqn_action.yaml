# Textbook variant (not a paper cell): DQN, action attack (obstacles, Eq. 6-7).
defaults: textbook_dqn_none.yaml
name: textbook_dqn_action
attacks:
  - {type: action, lambda: 3, mu: 150, sigma: 60, d_min: 40, d_max: 300}
