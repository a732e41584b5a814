# Labels "unit" and "sim": run again under the sanitizers (ctest --preset asan -L unit) and in
# Debug, with the cache checks on (ctest --preset debug -L sim), by scripts/test.sh.
set_property(DIRECTORY APPEND PROPERTY LABELS unit sim)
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
# Its own main, which skips (exit 77) where the debug checks are compiled out (all but Debug).
add_executable(dcheck_test dcheck_test.cc)
target_link_libraries(dcheck_test PRIVATE Catch2::Catch2 fullcycle_env)
fullcycle_set_warnings(dcheck_test)
add_test(NAME dcheck_test COMMAND dcheck_test)
set_tests_properties(dcheck_test PROPERTIES SKIP_RETURN_CODE 77)
