# Table 2 cell: dueling x none (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dueling.yaml, parts/none.yaml]
name: dueling_none
