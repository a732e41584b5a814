# fullcycle_lib: config (YAML -> typed structs), trajectory files, experiment runner, metrics.
add_library(fullcycle_lib
  config_file.cc
  config_lookup.cc
  env_config_yaml.cc
  json_text.cc
  key_doc.cc
  replay.cc
  report_data.cc
  report_write.cc
  trajectory_compare.cc
  trajectory_file.cc
  trajectory_record.cc
  yaml_fields.cc
)
target_include_directories(fullcycle_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_lib PUBLIC fullcycle_env yaml-cpp nlohmann_json::nlohmann_json
                                           spdlog::spdlog)
fullcycle_set_warnings(fullcycle_lib)

# The experiment runner (trains agents/ learners, so LibTorch comes in through fullcycle_agents).
target_sources(fullcycle_lib PRIVATE
  agent_config_yaml.cc
  attack_config_yaml.cc
  compute_setup.cc
  config_checks.cc
  config_keys.cc
  csv.cc
  evaluate.cc
  experiment_config.cc
  metrics.cc
  progress.cc
  run_dir.cc
  runner.cc
  stop_signal.cc
  training_run.cc
)
target_link_libraries(fullcycle_lib PUBLIC fullcycle_agents fullcycle_attacks)
# The commit recorded in every run's config.yaml and train.log, taken on every build (not once at
# configure time), see cmake/GitCommit.cmake.
find_package(Git QUIET)
set(git_commit_source ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cc)
add_custom_target(fullcycle_git_commit
  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${git_commit_source} -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${git_commit_source}
  COMMENT "Recording the source commit"
  VERBATIM)
target_sources(fullcycle_lib PRIVATE ${git_commit_source})
add_dependencies(fullcycle_lib fullcycle_git_commit)
target_compile_definitions(fullcycle_lib PUBLIC FULLCYCLE_VERSION="${PROJECT_VERSION}")
