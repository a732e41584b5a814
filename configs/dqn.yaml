# DQN (target r + gamma max_a Q_target(s', a)), no attack, paper settings.
defaults: defaults.yaml
name: dqn
agent:
  algorithm: dqn
