# Table 2 cell: ddqn x reward (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/reward.yaml]
name: ddqn_reward
