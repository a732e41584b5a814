# Tests of agents/.
# Label "unit": run again under the sanitizers by scripts/test.sh (ctest --preset asan -L unit).
set_property(DIRECTORY APPEND PROPERTY LABELS unit)
fullcycle_add_test(agent_config_test agent_config_test.cc LIBS fullcycle_agents)
fullcycle_add_test(replay_buffer_test replay_buffer_test.cc LIBS fullcycle_agents)
fullcycle_add_test(exploration_test exploration_test.cc LIBS fullcycle_agents)
fullcycle_add_test(flat_ops_test flat_ops_test.cc LIBS fullcycle_agents)
fullcycle_add_test(q_network_test q_network_test.cc LIBS fullcycle_agents)
fullcycle_add_test(learner_test learner_test.cc LIBS fullcycle_agents)
fullcycle_add_test(fast_update_test fast_update_test.cc LIBS fullcycle_agents)
fullcycle_add_test(small_gemm_test small_gemm_test.cc LIBS fullcycle_agents)
fullcycle_add_test(input_gradient_test input_gradient_test.cc LIBS fullcycle_agents)
fullcycle_add_test(checkpoint_test checkpoint_test.cc LIBS fullcycle_agents)
fullcycle_add_test(checkpoint_fuzz_test checkpoint_fuzz_test.cc LIBS fullcycle_agents)
# Label "slow": 10 s or more (see test/CMakeLists.txt).
set_property(TEST checkpoint_fuzz_test APPEND PROPERTY LABELS slow)
