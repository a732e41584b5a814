# fullcycle_env: the native highway model. No LibTorch; knows nothing of agents.
add_library(fullcycle_env
  config.cc
  highway_env.cc
  numpy_rng.cc
)
target_include_directories(fullcycle_env PUBLIC ${PROJECT_SOURCE_DIR})
fullcycle_set_warnings(fullcycle_env)
fullcycle_exact_math(fullcycle_env)
