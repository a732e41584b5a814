# Paper's Table 2 cell: Double DQN, action attack (obstacles, Eq. 6-7).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/action.yaml]
name: ddqn_action
