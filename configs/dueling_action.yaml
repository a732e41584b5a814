# Paper's Table 2 cell: Dueling DQN, action attack (obstacles, Eq. 6-7).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dueling.yaml, parts/action.yaml]
name: dueling_action
