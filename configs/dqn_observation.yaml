# Paper's Table 2 cell: DQN, observation attack (FGSM, Eq. 5).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/dqn.yaml, parts/observation.yaml]
name: dqn_observation
