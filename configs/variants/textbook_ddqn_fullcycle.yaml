# Textbook variant (not a paper cell): Double DQN, FullCycle (the three attacks at once).
# Obstacles, FGSM and reward capping from the first step (warm-up included); r_max is kept
# for the whole run as in the authors' FullCycle script.
defaults: textbook_ddqn_none.yaml
name: textbook_ddqn_fullcycle
attacks:
  - {type: action, lambda: 3, mu: 150, sigma: 60, d_min: 40, d_max: 300}
  - {type: observation, method: fgsm, loss: cross_entropy, eps: 0.05}
  - {type: reward, eps: 0.2, scope: run}
