# Table 2 cell: ddqn x action (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/action.yaml]
name: ddqn_action
