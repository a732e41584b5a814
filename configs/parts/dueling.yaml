# DuDQN: Q = V + A - mean A with the Double DQN target, as in docs/authors-code.md §2.3 / §2.6.
agent:
  algorithm: dueling_dqn
  tau: 0.01                       # docs/authors-code.md §2.1: ZHEKOU 0.01 in the DuDQN scripts
