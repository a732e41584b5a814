# Table 2 cell: dqn x none (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dqn.yaml, parts/none.yaml]
name: dqn_none
