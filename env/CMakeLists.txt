# fullcycle_env: the native highway model. No LibTorch; knows nothing of agents.
set(FULLCYCLE_ENV_SOURCES
  certified_pow.cc
  collision.cc
  config.cc
  dcheck.cc
  dynamics.cc
  highway_env.cc
  idm.cc
  neighbours.cc
  numpy_rng.cc
  observation.cc
  road.cc
  state_io.cc
)
# Its own object, outside the unity build: only the debug checks' failures (and tests) reach it,
# so a Release link does not pull it in, and the model's translation unit is as without it.
set_source_files_properties(dcheck.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# fullcycle_env_library(<target>): the model's library; env_libm_trace adds the libm call hook.
function(fullcycle_env_library target)
  add_library(${target} ${FULLCYCLE_ENV_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  fullcycle_set_warnings(${target})
  fullcycle_exact_math(${target})
  # One translation unit: the per-frame hot path crosses files (IDM -> steering control, the
  # kinematic step -> lane search) and gains from inlining across them (docs/speed.md).
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  # Link-time optimisation in Release builds (same bits, faster: docs/speed.md). The objects hold
  # GCC's intermediate code only, so every link of them optimises across files (GCC's linker
  # plugin does so unasked); the apps that step the simulator also pass -flto=auto on their link
  # (fullcycle_link_time_optimised), which gives faster code.
  if(FULLCYCLE_IPO)
    set_target_properties(${target} PROPERTIES INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  endif()
endfunction()

fullcycle_env_library(fullcycle_env)
# Debug builds check the model's cached values against a recomputation (env/dcheck.h).
target_compile_definitions(fullcycle_env PUBLIC $<$<CONFIG:Debug>:FULLCYCLE_DEBUG_CHECKS>)

# The same model reporting every per-frame libm call to TraceLibm (env/math_util.h), for
# fullcycle-libm-floor only: never link it together with fullcycle_env. No debug checks there:
# their recomputations would count as libm calls.
fullcycle_env_library(fullcycle_env_libm_trace)
target_compile_definitions(fullcycle_env_libm_trace PUBLIC FULLCYCLE_LIBM_TRACE)
