# Table 2 cell: dqn x observation (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dqn.yaml, parts/observation.yaml]
name: dqn_observation
