# Table 2 cell: ddqn x observation (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/observation.yaml]
name: ddqn_observation
