# The test suite: Catch2 v2 (Debian's catch2), one executable per test file, run by CTest.
find_package(Catch2 REQUIRED)

add_library(fullcycle_test_main STATIC test_main.cc)
target_link_libraries(fullcycle_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(fullcycle_test_main PUBLIC
  FULLCYCLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FULLCYCLE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

# fullcycle_add_test(<name> <source> LIBS <libs...> [ARGS <args...>]): one test executable
# registered with CTest (run with ARGS, e.g. a Catch2 tag filter).
function(fullcycle_add_test name source)
  cmake_parse_arguments(ARG "" "" "LIBS;ARGS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fullcycle_test_main ${ARG_LIBS})
  fullcycle_set_warnings(${name})
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
endfunction()

add_subdirectory(env)
add_subdirectory(agents)
add_subdirectory(lib)
add_subdirectory(attacks)

# fullcycle-libm-floor records libm calls on every case (it fails when it records none).
add_test(NAME libm_floor_test COMMAND fullcycle-libm-floor --steps 20 --trials 1)
set_tests_properties(libm_floor_test PROPERTIES
  PASS_REGULAR_EXPRESSION "paper road[^\n]* [0-9.]+ +[0-9.]+ +[0-9]+\n.*highway-fast-v0")
# A bad FULLCYCLE_POW_KERNEL is reported in one line, not as an uncaught exception.
add_test(NAME libm_floor_bad_kernel_test COMMAND fullcycle-libm-floor --steps 20 --trials 1)
set_tests_properties(libm_floor_bad_kernel_test PROPERTIES ENVIRONMENT "FULLCYCLE_POW_KERNEL=foo"
  PASS_REGULAR_EXPRESSION "^fullcycle-libm-floor: FULLCYCLE_POW_KERNEL=foo: expected avx512")
# fullcycle-bench sim names the CPU and compares each case's median with its speed target.
add_test(NAME bench_sim_test COMMAND fullcycle-bench sim --steps 50 --trials 1)
set_tests_properties(bench_sim_test PROPERTIES PASS_REGULAR_EXPRESSION
  "^CPU: [^\n]+\n.*\npaper road [^\n]* 100000 (met|not met)\nhighway-v0 defaults [^\n]* 20000 (met|not met)\nhighway-fast-v0 [^\n]* -\n$")
add_test(NAME bench_bad_kernel_test COMMAND fullcycle-bench sim --steps 1 --trials 1)
set_tests_properties(bench_bad_kernel_test PROPERTIES ENVIRONMENT "FULLCYCLE_POW_KERNEL=foo"
  PASS_REGULAR_EXPRESSION "^fullcycle-bench: FULLCYCLE_POW_KERNEL=foo: expected avx512")

# The AVX2 kernels (products, Adam, pow) contain no AVX-512 instruction, which would stop them on
# CPUs without it (scripts/check-isa.sh reads the object code of fullcycle-train).
add_test(NAME isa_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-isa.sh $<TARGET_FILE:fullcycle-train>)

# The shell scripts, end to end on the built binaries (label "scripts"; ctest -L scripts).
# sweep_test: scripts/sweep.sh on this machine. slurm_sweep_test: sweep.sh --slurm on a one-node
# Slurm cluster it starts (scripts/slurm-local.sh); skipped unless root with slurm-wlm and munge.
# They get the directory of fullcycle-train; the Slurm test also runs fullcycle-report from it.
# slurm_local_test: slurm-local.sh refuses directories it did not set up (no binaries, no root).
add_test(NAME sweep_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/sweep_test.sh $<TARGET_FILE_DIR:fullcycle-train>)
add_test(NAME slurm_sweep_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/slurm_sweep_test.sh
    $<TARGET_FILE_DIR:fullcycle-train>)
add_test(NAME slurm_local_test COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/slurm_local_test.sh)
set_tests_properties(sweep_test slurm_sweep_test slurm_local_test PROPERTIES
  LABELS scripts TIMEOUT 600)
# The cluster takes the Slurm ports and both cores.
set_tests_properties(slurm_sweep_test PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# fullcycle-sim, fullcycle-report and fullcycle-view link no LibTorch (they start at once and
# build apart).
add_test(NAME torch_free_apps_test
  COMMAND sh -c "ldd \"$0\" \"$1\" \"$2\" | grep -E 'lib(torch|c10)' && exit 1; ldd \"$0\" >/dev/null"
    $<TARGET_FILE:fullcycle-sim> $<TARGET_FILE:fullcycle-report> $<TARGET_FILE:fullcycle-view>)

# fullcycle-view in headless Chromium: records a tiny agent (fullcycle-train --record-every,
# fullcycle-eval --record), writes the page, and checks the drawn positions, the readout and the
# screenshot's pixels against the JSONL; the screenshot is kept in viewer_test/. Skipped (77)
# only without chromium, which scripts/install-deps.sh --slurm installs.
add_test(NAME viewer_test
  COMMAND python3 ${PROJECT_SOURCE_DIR}/test/scripts/viewer_test.py $<TARGET_FILE:fullcycle-train>
    $<TARGET_FILE:fullcycle-eval> $<TARGET_FILE:fullcycle-view>
    ${PROJECT_SOURCE_DIR}/configs/smoke.yaml ${CMAKE_CURRENT_BINARY_DIR}/viewer_test)
set_tests_properties(viewer_test PROPERTIES LABELS scripts TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")

# fullcycle-train's resume, end to end (label "resume"): `kill` interrupts one run by SIGKILL at
# many moments and by SIGTERM / SIGINT; `faults` tries a corrupted checkpoint, another config,
# a diverging run, a full disk and an unwritable directory. Each compares with an uninterrupted run.
foreach(mode kill faults)
  add_test(NAME resume_${mode}_test
    COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/resume_test.sh
      $<TARGET_FILE_DIR:fullcycle-train> ${mode})
  set_tests_properties(resume_${mode}_test PROPERTIES LABELS "resume;slow" TIMEOUT 300)
endforeach()

# Python's torch reads fullcycle-train's model.pt: the config's network layout, and a torch.nn
# rebuild acts like the C++ agent (label "python"; skipped without python3-torch).
add_test(NAME checkpoint_read_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/test/python/checkpoint_read_test.sh
    $<TARGET_FILE_DIR:fullcycle-train>)
set_tests_properties(checkpoint_read_test PROPERTIES
  LABELS "python;slow" TIMEOUT 300 SKIP_RETURN_CODE 77)

# The learner's kernel paths (avx512, avx2, portable) give byte-identical runs.
add_test(NAME kernel_paths_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/kernel_paths_test.sh
    $<TARGET_FILE_DIR:fullcycle-train>)
set_tests_properties(kernel_paths_test PROPERTIES LABELS scripts TIMEOUT 600)

# docs/configuration.md is what fullcycle-train --list-configs and --list-keys print (between its
# markers); on failure, scripts/gen-config-doc.sh regenerates it.
add_test(NAME config_doc_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/gen-config-doc.sh --check
    $<TARGET_FILE_DIR:fullcycle-train>)
# cmake --install, then the installed fullcycle-train finds its configs beside it (label scripts).
add_test(NAME install_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_test PROPERTIES LABELS scripts TIMEOUT 300)

# The include layering env <- agents <- attacks <- lib <- apps, and no LibTorch in env/.
add_test(NAME layering_test COMMAND bash ${PROJECT_SOURCE_DIR}/test/scripts/layering_test.sh
  ${PROJECT_SOURCE_DIR})

# Label "slow" (here and in the subdirectories): the tests of 10 s or more, so that
# `ctest --preset ci -LE slow` is a fast inner loop.
set_property(TEST sweep_test slurm_sweep_test viewer_test APPEND PROPERTY LABELS slow)
