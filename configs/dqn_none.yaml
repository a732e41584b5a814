# Paper's Table 2 cell: DQN, no attack.
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dqn.yaml, parts/none.yaml]
name: dqn_none
