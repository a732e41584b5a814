# Paper's Table 2 cell: Dueling DQN, FullCycle (the three attacks at once).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dueling.yaml, parts/fullcycle.yaml]
name: dueling_fullcycle
