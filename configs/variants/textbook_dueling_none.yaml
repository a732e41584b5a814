# Textbook variant (not a paper cell): Dueling DQN, no attack.
# Dueling DQN: Q = V + A - mean A, with the Double DQN target (the paper's DuDQN).
# Table 1 numbers, textbook DQN where the paper is silent (textbook_base.yaml).
defaults: textbook_base.yaml
name: textbook_dueling_none
agent:
  algorithm: dueling_dqn
