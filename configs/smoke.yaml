# A tiny run for CI and first checks: small networks, a short budget (seconds, not hours).
defaults: variants/textbook_base.yaml
name: smoke
env:
  duration: 20                    # [s] short episodes
agent:
  algorithm: double_dqn
  network:
    hidden: [64, 64]
    stream_hidden: [64]
  replay_capacity: 1000
  warmup: 200
  updates: 1500
