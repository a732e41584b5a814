# Table 2 cell: dqn x reward (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dqn.yaml, parts/reward.yaml]
name: dqn_reward
