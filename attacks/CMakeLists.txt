# fullcycle_attacks: env decorators (reward capping, lane obstacles) and the observation attacks
# (FGSM / PGD / uniform on a differentiable Q function), composed from a config's attack list.
add_library(fullcycle_attacks
  attack_set.cc
  lane_obstacles.cc
  observation_attack.cc
  reward_capping.cc
  sampling.cc
)
target_include_directories(fullcycle_attacks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_attacks PUBLIC fullcycle_env fullcycle_agents)
fullcycle_set_warnings(fullcycle_attacks)
