# Paper's Table 2 cell: DQN, reward attack (capping, Eq. 8).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dqn.yaml, parts/reward.yaml]
name: dqn_reward
