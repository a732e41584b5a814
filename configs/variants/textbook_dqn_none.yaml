# Textbook variant (not a paper cell): DQN, no attack.
# DQN: target r + gamma max_a Q_target(s', a).
# Table 1 numbers, textbook DQN where the paper is silent (textbook_base.yaml).
defaults: textbook_base.yaml
name: textbook_dqn_none
agent:
  algorithm: dqn
