# fullcycle_agents: torch::nn Q-networks, replay, DQN / Double / Dueling learners.
add_library(fullcycle_agents
  agent_config.cc
  atomic_file.cc
  checkpoint.cc
  exploration.cc
  flat_ops.cc
  flat_parameters.cc
  learner.cc
  q_kernels.cc
  q_network.cc
  replay_buffer.cc
  small_gemm.cc
  single_thread.cc
  td_target.cc
  textbook_update.cc
  weight_init.cc
)
target_include_directories(fullcycle_agents PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fullcycle_agents SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(fullcycle_agents PUBLIC fullcycle_env ${TORCH_LIBRARIES})
fullcycle_set_warnings(fullcycle_agents)
# No FMA contraction: the fused passes round like torch's separate kernels.
target_compile_options(fullcycle_agents PRIVATE -ffp-contract=off)
# sqrtf in the Adam loop vectorises only without errno (the result stays correctly rounded).
set_source_files_properties(flat_ops.cc small_gemm.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
