# fullcycle_agents: torch::nn Q-networks, replay, DQN / Double / Dueling learners.
