# Paper's Table 2 cell: Dueling DQN, reward attack (capping, Eq. 8).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dueling.yaml, parts/reward.yaml]
name: dueling_reward
