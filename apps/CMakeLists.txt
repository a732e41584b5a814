# Thin mains: parse CLI11 flags, load the config, call lib.

# fullcycle-bench: `sim` (simulator steps/s), `train` (learner update time) and `loop` (whole
# training iterations).
add_executable(fullcycle-bench fullcycle_bench.cc bench/fma_peak.cc bench/loop_bench.cc
  bench/sim_bench.cc bench/train_bench.cc)
target_link_libraries(fullcycle-bench PRIVATE fullcycle_lib CLI11::CLI11)
fullcycle_set_warnings(fullcycle-bench)
fullcycle_link_time_optimised(fullcycle-bench)

# fullcycle-libm-floor: the time of the simulator's glibc calls alone (the env build with the
# libm hook; it links nothing else of the project).
add_executable(fullcycle-libm-floor bench/libm_floor.cc)
target_link_libraries(fullcycle-libm-floor PRIVATE fullcycle_env_libm_trace CLI11::CLI11)
fullcycle_set_warnings(fullcycle-libm-floor)
fullcycle_link_time_optimised(fullcycle-libm-floor)
fullcycle_exact_math(fullcycle-libm-floor)

# fullcycle-sim: replays a seeded action sequence and writes the trajectory (JSON lines). Links
# no LibTorch (fullcycle_config is the torch-free part of lib/).
add_executable(fullcycle-sim fullcycle_sim.cc)
target_link_libraries(fullcycle-sim PRIVATE fullcycle_config CLI11::CLI11 spdlog::spdlog)
fullcycle_set_warnings(fullcycle-sim)
fullcycle_link_time_optimised(fullcycle-sim)

# fullcycle-train: trains one agent from a YAML config, writes the metrics to CSV.
add_executable(fullcycle-train fullcycle_train.cc)
target_link_libraries(fullcycle-train PRIVATE fullcycle_lib CLI11::CLI11)
fullcycle_set_warnings(fullcycle-train)
fullcycle_link_time_optimised(fullcycle-train)

# fullcycle-eval: a saved agent's metrics under a config's attacks, without learning.
add_executable(fullcycle-eval fullcycle_eval.cc)
target_link_libraries(fullcycle-eval PRIVATE fullcycle_lib CLI11::CLI11)
fullcycle_set_warnings(fullcycle-eval)
fullcycle_link_time_optimised(fullcycle-eval)

# fullcycle-report: Table 2 (statistics over seeds, paper values beside), Fig. 4 curves, the
# test-time matrix. Links no LibTorch (fullcycle_report builds on fullcycle_trajectory).
add_executable(fullcycle-report fullcycle_report.cc)
target_link_libraries(fullcycle-report PRIVATE fullcycle_report CLI11::CLI11)
fullcycle_set_warnings(fullcycle-report)

# fullcycle-view: trajectory files -> one self-contained HTML page playing the episodes. Links
# no LibTorch (fullcycle_view builds on fullcycle_trajectory, not fullcycle_lib).
add_executable(fullcycle-view fullcycle_view.cc)
target_link_libraries(fullcycle-view PRIVATE fullcycle_view CLI11::CLI11)
fullcycle_set_warnings(fullcycle-view)

install(TARGETS fullcycle-train fullcycle-sim fullcycle-bench fullcycle-libm-floor fullcycle-eval
                fullcycle-report fullcycle-view
        RUNTIME DESTINATION bin)
