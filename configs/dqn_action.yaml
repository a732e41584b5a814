# Paper's Table 2 cell: DQN, action attack (obstacles, Eq. 6-7).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dqn.yaml, parts/action.yaml]
name: dqn_action
