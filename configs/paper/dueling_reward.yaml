# Table 2 cell: dueling x reward (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dueling.yaml, parts/reward.yaml]
name: dueling_reward
