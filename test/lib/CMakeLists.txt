# Tests of lib/ and the apps. Those of the torch-free libraries (fullcycle_trajectory,
# fullcycle_config, fullcycle_report, fullcycle_view) link only them.
fullcycle_add_test(yaml_fields_test yaml_fields_test.cc LIBS fullcycle_config)
fullcycle_add_test(env_config_yaml_test env_config_yaml_test.cc LIBS fullcycle_config)
fullcycle_add_test(json_text_test json_text_test.cc LIBS fullcycle_trajectory)
fullcycle_add_test(csv_test csv_test.cc LIBS fullcycle_report)
fullcycle_add_test(trajectory_file_test trajectory_file_test.cc LIBS fullcycle_config)
fullcycle_add_test(replay_golden_test replay_golden_test.cc LIBS fullcycle_config)
# The recorded trajectories replayed in Debug too, with the model's cache checks on.
set_property(TEST replay_golden_test APPEND PROPERTY LABELS sim)
# The viewer's library, without LibTorch.
fullcycle_add_test(episode_view_test episode_view_test.cc LIBS fullcycle_view)

# fullcycle-sim end to end: the test runs the built binary.
fullcycle_add_test(fullcycle_sim_test fullcycle_sim_test.cc LIBS fullcycle_config)
target_compile_definitions(fullcycle_sim_test PRIVATE
  FULLCYCLE_SIM_BINARY="$<TARGET_FILE:fullcycle-sim>")
add_dependencies(fullcycle_sim_test fullcycle-sim)

# The runner, its config and metrics.
fullcycle_add_test(metrics_test metrics_test.cc LIBS fullcycle_lib)
fullcycle_add_test(experiment_config_test experiment_config_test.cc LIBS fullcycle_lib)
fullcycle_add_test(config_lookup_test config_lookup_test.cc LIBS fullcycle_lib)
fullcycle_add_test(config_keys_test config_keys_test.cc LIBS fullcycle_lib)
fullcycle_add_test(runner_test runner_test.cc LIBS fullcycle_lib)
fullcycle_add_test(run_dir_test run_dir_test.cc LIBS fullcycle_lib)
fullcycle_add_test(attack_config_test attack_config_test.cc LIBS fullcycle_lib)
fullcycle_add_test(report_test report_test.cc LIBS fullcycle_report)
fullcycle_add_test(report_stats_test report_stats_test.cc LIBS fullcycle_report)
# Agent recordings of training and evaluation (fullcycle-train --record-every, fullcycle-eval
# --record).
fullcycle_add_test(recording_test recording_test.cc LIBS fullcycle_lib)

# fullcycle-train end to end.
fullcycle_add_test(fullcycle_train_test fullcycle_train_test.cc)
target_compile_definitions(fullcycle_train_test PRIVATE
  FULLCYCLE_TRAIN_BINARY="$<TARGET_FILE:fullcycle-train>")
add_dependencies(fullcycle_train_test fullcycle-train)

# fullcycle-eval end to end (on a checkpoint from fullcycle-train).
fullcycle_add_test(fullcycle_eval_test fullcycle_eval_test.cc)
target_compile_definitions(fullcycle_eval_test PRIVATE
  FULLCYCLE_TRAIN_BINARY="$<TARGET_FILE:fullcycle-train>"
  FULLCYCLE_EVAL_BINARY="$<TARGET_FILE:fullcycle-eval>")
add_dependencies(fullcycle_eval_test fullcycle-train fullcycle-eval)

# The config loader and the trajectory reader under fuzzing: derived inputs in process, and a
# sample of them through fullcycle-train (config_fuzz_cli_test, the same cases) and fullcycle-sim.
fullcycle_add_test(config_fuzz_test config_fuzz_test.cc LIBS fullcycle_lib ARGS "~[cli]")
target_compile_definitions(config_fuzz_test PRIVATE
  FULLCYCLE_TRAIN_BINARY="$<TARGET_FILE:fullcycle-train>")
add_dependencies(config_fuzz_test fullcycle-train)
add_test(NAME config_fuzz_cli_test COMMAND config_fuzz_test "[cli]")
set_tests_properties(config_fuzz_cli_test PROPERTIES
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
fullcycle_add_test(trajectory_fuzz_test trajectory_fuzz_test.cc LIBS fullcycle_config)
target_compile_definitions(trajectory_fuzz_test PRIVATE
  FULLCYCLE_SIM_BINARY="$<TARGET_FILE:fullcycle-sim>")
add_dependencies(trajectory_fuzz_test fullcycle-sim)
# Label "slow": 10 s or more (see test/CMakeLists.txt).
set_property(TEST fullcycle_sim_test config_fuzz_test config_fuzz_cli_test trajectory_fuzz_test
  APPEND PROPERTY LABELS slow)
