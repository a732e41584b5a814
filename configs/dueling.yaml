# Dueling DQN (Q = V + A - mean A, with the Double DQN target: the paper's DuDQN), no attack.
defaults: defaults.yaml
name: dueling
agent:
  algorithm: dueling_dqn
