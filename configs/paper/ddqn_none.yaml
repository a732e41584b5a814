# Table 2 cell: ddqn x none (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/none.yaml]
name: ddqn_none
