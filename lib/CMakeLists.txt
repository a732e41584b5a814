# fullcycle_trajectory: trajectory records and files as JSON lines, without LibTorch (what
# fullcycle-view needs of lib/).
add_library(fullcycle_trajectory
  json_text.cc
  trajectory_lines.cc
  trajectory_record.cc
  yaml_fields.cc
)
target_include_directories(fullcycle_trajectory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_trajectory PUBLIC fullcycle_env yaml-cpp
                                                  nlohmann_json::nlohmann_json)
fullcycle_set_warnings(fullcycle_trajectory)

# fullcycle_view: the self-contained HTML player of trajectory files (fullcycle-view). Its page
# template (view/) is embedded at build time as C++ raw strings, see cmake/EmbedText.cmake.
set(view_template ${CMAKE_CURRENT_SOURCE_DIR}/view/page.html
                  ${CMAKE_CURRENT_SOURCE_DIR}/view/page.css
                  ${CMAKE_CURRENT_SOURCE_DIR}/view/page.js)
set(view_template_header ${CMAKE_CURRENT_BINARY_DIR}/generated/lib/view_template.h)
add_custom_command(
  OUTPUT ${view_template_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${view_template_header} "-DINPUTS=${view_template}"
          -DNAMESPACE=fullcycle::lib -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${view_template} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the viewer's page template"
  VERBATIM)
add_library(fullcycle_view
  episode_view.cc
  view_page.cc
  ${view_template_header}
)
target_include_directories(fullcycle_view PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fullcycle_view PUBLIC fullcycle_trajectory)
fullcycle_set_warnings(fullcycle_view)

# fullcycle_report: reading run directories and writing fullcycle-report's tables and plots,
# without LibTorch (fullcycle-report links only this).
add_library(fullcycle_report
  csv.cc
  eval_settings.cc
  report_contrasts.cc
  report_data.cc
  report_eval.cc
  report_plots.cc
  report_stats.cc
  report_tables.cc
  report_write.cc
)
target_include_directories(fullcycle_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_report PUBLIC fullcycle_trajectory yaml-cpp)
fullcycle_set_warnings(fullcycle_report)

# fullcycle_config: config files (YAML -> the env's and the attacks' typed structs, includes,
# look-up), trajectory files and their replay, without LibTorch (what fullcycle-sim links).
add_library(fullcycle_config
  attack_config_yaml.cc
  config_file.cc
  config_lookup.cc
  env_config_yaml.cc
  key_doc.cc
  replay.cc
  trajectory_compare.cc
  trajectory_file.cc
)
target_include_directories(fullcycle_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_config PUBLIC fullcycle_trajectory fullcycle_env_attacks yaml-cpp
                                              nlohmann_json::nlohmann_json)
fullcycle_set_warnings(fullcycle_config)

# fullcycle_lib: the experiment runner, its config sections and metrics (trains agents/
# learners, so LibTorch comes in through fullcycle_agents).
add_library(fullcycle_lib
  agent_config_yaml.cc
  compute_setup.cc
  config_checks.cc
  config_keys.cc
  episode_recorder.cc
  evaluate.cc
  eval_matrix.cc
  experiment_config.cc
  metrics.cc
  progress.cc
  run_dir.cc
  runner.cc
  stop_signal.cc
  training_run.cc
)
target_include_directories(fullcycle_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fullcycle_lib PUBLIC fullcycle_config fullcycle_report fullcycle_agents
                                           fullcycle_attacks spdlog::spdlog)
fullcycle_set_warnings(fullcycle_lib)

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
