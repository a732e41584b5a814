# Table 2 cell: dqn x fullcycle (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dqn.yaml, parts/fullcycle.yaml]
name: dqn_fullcycle
