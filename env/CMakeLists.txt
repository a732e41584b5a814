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
# One translation unit: the per-frame hot path crosses files (IDM -> steering control, the
# kinematic step -> lane search), and inlining across them is worth about 3% of simulator time.
set_target_properties(fullcycle_env PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
