# Double DQN: target r + gamma Q_target(s', argmax_a Q_online(s', a)).
agent:
  algorithm: double_dqn
  tau: 0.1                        # docs/authors-code.md §2.1: ZHEKOU 0.1 in the DDQN scripts
