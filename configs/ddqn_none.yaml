# Paper's Table 2 cell: Double DQN, no attack.
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/none.yaml]
name: ddqn_none
