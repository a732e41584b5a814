# DQN: target r + gamma max_a Q_target(s', a) (paper Eq. 1-2).
agent:
  algorithm: dqn
  tau: 0.01                       # docs/authors-code.md §2.1: ZHEKOU 0.01 in the DQN scripts
