# Tests of attacks/: the conformance suite on every decorator, then each attack's own checks.
fullcycle_add_test(sampling_test sampling_test.cc LIBS fullcycle_attacks)
fullcycle_add_test(reward_capping_test reward_capping_test.cc LIBS fullcycle_attacks)
fullcycle_add_test(lane_obstacles_test lane_obstacles_test.cc LIBS fullcycle_attacks)
fullcycle_add_test(observation_attack_test observation_attack_test.cc LIBS fullcycle_attacks)
# FullCycle end to end: the runner with all three attacks.
fullcycle_add_test(fullcycle_e2e_test fullcycle_e2e_test.cc LIBS fullcycle_lib)
# Label "unit": run again under the sanitizers by scripts/test.sh (ctest --preset asan -L unit).
set_tests_properties(sampling_test reward_capping_test lane_obstacles_test observation_attack_test
  PROPERTIES LABELS unit)
