# Textbook variant (not a paper cell): Double DQN, no attack.
# Double DQN: target r + gamma Q_target(s', argmax_a Q_online(s', a)).
# Table 1 numbers, textbook DQN where the paper is silent (textbook_base.yaml).
defaults: textbook_base.yaml
name: textbook_ddqn_none
agent:
  algorithm: double_dqn
