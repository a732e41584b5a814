# The run that the resume and fault tests interrupt: all three attacks on, a checkpoint every 50
# updates (several per second), about 2 s of training.
defaults: ../../configs/smoke.yaml
name: resume
agent:
  updates: 6000
  network:
    hidden: [256, 256]
run:
  checkpoint_every: 50
attacks:
  - {type: action, lambda: 2, mu: 150, sigma: 60, d_min: 40, d_max: 300}
  - {type: observation, method: fgsm, eps: 0.05, probability: 0.5}
  - {type: reward, eps: 0.2, scope: run}
