# Double DQN (target r + gamma Q_target(s', argmax_a Q_online(s', a))), no attack, paper settings.
defaults: defaults.yaml
name: ddqn
agent:
  algorithm: double_dqn
