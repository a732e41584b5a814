# Paper's Table 2 cell: Double DQN, observation attack (FGSM, Eq. 5).
# Table 1 settings and the FullCycle authors' choices; parts/ gives each one's source.
defaults: [parts/base.yaml, parts/ddqn.yaml, parts/observation.yaml]
name: ddqn_observation
