# Table 2 cell: dueling x fullcycle (paper settings; see parts/ for each choice and its source).
defaults: [parts/base.yaml, parts/dueling.yaml, parts/fullcycle.yaml]
name: dueling_fullcycle
