# Table 2 cell: dueling x observation (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dueling.yaml, parts/observation.yaml]
name: dueling_observation
