# fullcycle_env_attacks: the attack list's configs and its env decorators (reward capping, lane
# obstacles), without LibTorch: all that reading a config or replaying a trajectory needs.
add_library(fullcycle_env_attacks
  attack_set.cc
  lane_obstacles.cc
  observation_attack_config.cc
  reward_capping.cc
  sampling.cc
)
target_include_directories(fullcycle_env_attacks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_env_attacks PUBLIC fullcycle_env)
fullcycle_set_warnings(fullcycle_env_attacks)

# fullcycle_attacks: the observation attacks (FGSM / PGD / uniform on a differentiable Q
# function) and the hook that applies a list's observation attacks in order.
add_library(fullcycle_attacks
  observation_attack.cc
  observation_chain.cc
)
target_link_libraries(fullcycle_attacks PUBLIC fullcycle_env_attacks fullcycle_agents)
fullcycle_set_warnings(fullcycle_attacks)
