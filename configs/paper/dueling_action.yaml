# Table 2 cell: dueling x action (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dueling.yaml, parts/action.yaml]
name: dueling_action
