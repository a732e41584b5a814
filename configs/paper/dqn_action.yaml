# Table 2 cell: dqn x action (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dqn.yaml, parts/action.yaml]
name: dqn_action
