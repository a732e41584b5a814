# Table 2 cell: ddqn x fullcycle (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/fullcycle.yaml]
name: ddqn_fullcycle
