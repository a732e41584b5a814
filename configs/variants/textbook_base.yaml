# Base of the textbook variants and smoke.yaml: Table 1 numbers, textbook DQN elsewhere.
# Included by variants/textbook_<algorithm>_none.yaml and ../smoke.yaml; keys there override these.
# Where the paper is silent this keeps agent:'s textbook defaults (hard target copies, a done
# mask, PyTorch's initialisation, decaying epsilon) and highway-v0's road; the paper's cells
# (../<algorithm>_<attack>.yaml) take the FullCycle authors' choices instead.
seed: 0
env:
  preset: highway-v0
  lanes_count: 5                  # Table 1 lanes_count
  vehicles_count: 19              # Table 1 vehicles_count
  simulation_frequency: 10        # Table 1 simu_freq [Hz]
  reward_speed_range: [20, 32]    # Table 1 reward_speed [m/s]
agent:
  lr: 0.001                       # Table 1 lr
  gamma: 0.9                      # Table 1 gamma
  batch_size: 20                  # Table 1 batch_size
  replay_capacity: 4000           # Table 1 mem_capacity 200, in batches of 20 (authors' code)
  warmup: 4000                    # learning starts with a full buffer (authors' code)
  updates: 200000                 # Table 1 train_times
run:
  success_rule: paper             # time limit reached, no collision, no unreasonable action
