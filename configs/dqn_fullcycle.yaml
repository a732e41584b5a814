# Paper's Table 2 cell: DQN, FullCycle (the three attacks at once).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dqn.yaml, parts/fullcycle.yaml]
name: dqn_fullcycle
