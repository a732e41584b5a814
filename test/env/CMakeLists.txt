# Label "unit": run again under the sanitizers by scripts/test.sh (ctest --preset asan -L unit).
set_property(DIRECTORY APPEND PROPERTY LABELS unit)
fullcycle_add_test(numpy_rng_test numpy_rng_test.cc LIBS fullcycle_env nlohmann_json::nlohmann_json)
fullcycle_add_test(highway_env_test highway_env_test.cc LIBS fullcycle_env)
fullcycle_add_test(math_util_test math_util_test.cc LIBS fullcycle_env)
fullcycle_add_test(neighbours_test neighbours_test.cc LIBS fullcycle_env)
fullcycle_add_test(collision_test collision_test.cc LIBS fullcycle_env)
fullcycle_add_test(idm_test idm_test.cc LIBS fullcycle_env)
fullcycle_exact_math(math_util_test)
# libquadmath (GCC's own) for the quad-precision check of the kernel's tables.
fullcycle_add_test(certified_pow_test certified_pow_test.cc LIBS fullcycle_env quadmath)
fullcycle_exact_math(certified_pow_test)
fullcycle_add_test(dynamics_test dynamics_test.cc LIBS fullcycle_env)
fullcycle_exact_math(dynamics_test)
