# fullcycle_lib: config (YAML -> typed structs), trajectory files, experiment runner, metrics.
add_library(fullcycle_lib
  env_config_yaml.cc
  json_text.cc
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
  csv_writer.cc
  evaluate.cc
  experiment_config.cc
  metrics.cc
  progress.cc
  runner.cc
)
target_link_libraries(fullcycle_lib PUBLIC fullcycle_agents fullcycle_attacks)
find_package(Git QUIET)
set(FULLCYCLE_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE FULLCYCLE_GIT_COMMIT
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
target_compile_definitions(fullcycle_lib PUBLIC
  FULLCYCLE_VERSION="${PROJECT_VERSION}" FULLCYCLE_GIT_COMMIT="${FULLCYCLE_GIT_COMMIT}"
  PRIVATE FULLCYCLE_SOURCE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
