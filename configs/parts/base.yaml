# Settings shared by every cell of the paper's Table 2. Numbers from the paper's Table 1; where
# the paper is silent, the FullCycle authors' code, cited by the sections of
# docs/authors-code.md ("§3.3" below is docs/authors-code.md §3.3).
seed: 0                           # the run seed (sweep.sh --seeds overrides it); §6 uses 2
env:
  preset: highway-v0              # docs/authors-code.md §3.1: the scripts make highway-v0
  lanes_count: 5                  # Table 1 lanes_count
  vehicles_count: 19              # Table 1 vehicles_count
  simulation_frequency: 10        # Table 1 simu_freq [Hz]
  policy_frequency: 1             # docs/authors-code.md §3.2: one action per second
  duration: 120                   # docs/authors-code.md §3.2: 120-step episodes
  reward_speed_range: [20, 32]    # Table 1 reward_speed [m/s]; Table 1 punish_speed [16, 22] is
                                  # declared but unused by the authors (§2.5): no key
  collision_reward: -1            # docs/authors-code.md §3.2
  high_speed_reward: 0.5          # docs/authors-code.md §3.2
  reward_function: reference      # docs/authors-code.md §2.5: the scripts' per-step reward,
                                  # mapped to [0, 1]
  correct_act_reward: 0.5         # docs/authors-code.md §3.2: bonus of a reasonable action
  observation:
    features: [x, y, vx, vy]      # docs/authors-code.md §3.3: "presence" removed from the
                                  # Kinematics features
  # The constants the authors changed in their highway-env copy, docs/authors-code.md §3.3:
  speed_limit: 20                 # road speed limit (upstream 30) [m/s]
  ego_initial_speed: 24           # ego spawn speed (upstream 25) [m/s]
  ego_target_speeds: [20, 22, 24, 26, 28, 30, 32]  # linspace(20, 32, 7) [m/s]
  ego_speed_tau: 0.2              # TAU_ACC 0.2 s (upstream 0.6), KP_A = 5
  ego_braking_factor: 1.1         # speed command x 1.1 when decelerating
  traffic_spawn_speed: 20         # traffic starts at the speed limit [m/s]
  spawn_spacing_base: 40          # create_random gap 40 + speed (upstream 12) [m]
agent:
  lr: 0.001                       # Table 1 lr (Adam)
  gamma: 0.9                      # Table 1 gamma
  batch_size: 20                  # Table 1 batch_size
  replay_capacity: 4000           # Table 1 mem_capacity 200 x batch 20 (docs/authors-code.md §2.1)
  warmup: 4000                    # docs/authors-code.md §2.4: learning starts with a full buffer
  updates: 200000                 # Table 1 train_times
  loss: mse                       # docs/authors-code.md §2.1: nn.MSELoss
  network:                        # docs/authors-code.md §2.2:
    hidden: [1024, 1024]          # DQN / DDQN 20-1024-1024-5
    stream_hidden: [1024]         # DuDQN V and A streams, one hidden layer each
    dueling_layout: separate_streams  # no shared trunk
    activation: relu
    init: normal                  # weight.data.normal_(0, 0.1), default biases
    init_sigma: 0.1
  target_update: soft             # docs/authors-code.md §2.3: Polyak update of the target net
  target_update_every: 60         # docs/authors-code.md §2.1: T_N_update_FQ = 60 learn steps
  bootstrap_terminals: true       # docs/authors-code.md §2.3: no done mask in the TD target
                                  # (the paper is silent)
  epsilon:
    schedule: constant            # docs/authors-code.md §2.4: epsilon is never changed
    start: 0.1                    # docs/authors-code.md §2.1: e = 0.1
run:
  # paper §4.2: time limit reached, no crash, no unreasonable action. The authors' code instead
  # ends an episode as a success once the road ahead is clear (docs/authors-code.md §5):
  # success_rule: clear_road.
  success_rule: paper
