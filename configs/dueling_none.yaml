# Paper's Table 2 cell: Dueling DQN, no attack.
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dueling.yaml, parts/none.yaml]
name: dueling_none
