# libFuzzer targets (docs/fuzzing.md): the path CSV reader, the scenario / problem file
# reader and the URDF-to-chain loader. Built with Clang only (PPFC_FUZZ, on by default in
# the Clang sanitizer build, scripts/build.sh asan), where the whole tree is compiled with
# -fsanitize=fuzzer-no-link (cmake/PpfcWarnings.cmake) so that libFuzzer sees the
# libraries' coverage. Each target is also a ctest entry: a short, deterministic run
# (a fixed seed and a fixed number of inputs, about 30 s each under ASan on the CI
# machine) seeded from a scratch copy of the corpus files of its format, failing on any
# finding. A gating test must not depend on a random seed or the machine's speed; the
# open-ended search is scripts/fuzz.sh (docs/fuzzing.md).
set(PPFC_FUZZ_SEED 20261217 CACHE STRING "libFuzzer -seed of the ctest fuzz runs")
set(PPFC_FUZZ_RUNS_path_csv 150000 CACHE STRING "Inputs of the ctest run of fuzz_path_csv")
set(PPFC_FUZZ_RUNS_scenario 12000 CACHE STRING "Inputs of the ctest run of fuzz_scenario")
set(PPFC_FUZZ_RUNS_urdf 30000 CACHE STRING "Inputs of the ctest run of fuzz_urdf")

set(_corpus ${PROJECT_SOURCE_DIR}/tests/corpus)
# tests/corpus/fuzz/<target>/: inputs of past findings that are not bad-input cases (a
# valid scenario that broke the to_json round trip, ...).
set(_seeds_path_csv ${_corpus}/csv ${_corpus}/fuzz/path_csv
  ${PROJECT_SOURCE_DIR}/scenarios/bioprinting_path.csv)
set(_seeds_scenario ${_corpus}/scenario ${_corpus}/ocp ${_corpus}/fuzz/scenario
  ${PROJECT_SOURCE_DIR}/scenarios)
set(_seeds_urdf ${_corpus}/urdf ${_corpus}/fuzz/urdf ${PROJECT_SOURCE_DIR}/robots/panda.urdf)

foreach(target path_csv scenario urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE ppfc_warnings)
  add_test(NAME fuzz_${target}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=$<TARGET_FILE:fuzz_${target}>
      "-DSEEDS=${_seeds_${target}}"
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/ctest-${target}
      -DRUNS=${PPFC_FUZZ_RUNS_${target}}
      -DSEED=${PPFC_FUZZ_SEED}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 900 LABELS fuzz)
  # Every seed once, no mutation: the regression check of past findings (seconds).
  add_test(NAME fuzz_regression_${target}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=$<TARGET_FILE:fuzz_${target}>
      "-DSEEDS=${_seeds_${target}}"
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regression-${target}
      -DRUNS=0
      -DSEED=${PPFC_FUZZ_SEED}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_regression_${target} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
target_link_libraries(fuzz_path_csv PRIVATE ppfc::problems)
target_link_libraries(fuzz_scenario PRIVATE ppfc::sim)
target_link_libraries(fuzz_urdf PRIVATE ppfc::kinematics)
