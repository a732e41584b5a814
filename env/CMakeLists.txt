# fullcycle_env: the native highway model. No LibTorch; knows nothing of agents.
add_library(fullcycle_env
  collision.cc
  config.cc
  dynamics.cc
  highway_env.cc
  idm.cc
  neighbours.cc
  numpy_rng.cc
  observation.cc
)
target_include_directories(fullcycle_env PUBLIC ${PROJECT_SOURCE_DIR})
fullcycle_set_warnings(fullcycle_env)
fullcycle_exact_math(fullcycle_env)
