# Reliability tests (label "reliability", all in CI): kill safety (22 seeded SIGKILL points),
# full disk, bad files, determinism with the real binary. The ASan/UBSan and TSan builds and
# the libFuzzer runs are tests of the main build too, labelled "slow" (CI runs them through
# .ci/checks.sh instead).
include(GoogleTest)
set(RELIABILITY_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${RELIABILITY_WORK_DIR})

# The hold shim (LD_PRELOAD): holds a run at its n-th commit until the test releases it, so
# that kills and stop signals land where the test chose (hold_shim.c, docs/RELIABILITY.md).
add_library(granular_hold MODULE hold_shim.c)
target_link_libraries(granular_hold PRIVATE ${CMAKE_DL_LIBS})
add_library(reliability_support STATIC child_process.cpp file_compare.cpp committed_prefix.cpp kill_harness.cpp hold.cpp)
target_link_libraries(reliability_support PUBLIC granular_h5md GTest::gtest)
target_compile_definitions(reliability_support PRIVATE GRANULAR_HOLD_SHIM="$<TARGET_FILE:granular_hold>")
add_dependencies(reliability_support granular_hold)

function(reliability_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE reliability_support granular_sim granular_test_main)
  add_dependencies(${name} granular)
  target_compile_definitions(${name} PRIVATE GRANULAR_EXE="$<TARGET_FILE:granular>"
                             RELIABILITY_WORK_DIR="${RELIABILITY_WORK_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

reliability_test(test_kill_run test_kill_run.cpp)
# `granular sweep` exists once cli/ compiles cmd_sweep.cpp (with granular_farm).
get_target_property(reliability_cli_sources granular SOURCES)
if("cmd_sweep.cpp" IN_LIST reliability_cli_sources)
  reliability_test(test_kill_sweep test_kill_sweep.cpp)
  target_link_libraries(test_kill_sweep PRIVATE nlohmann_json::nlohmann_json)
endif()
reliability_test(test_full_disk test_full_disk.cpp)
reliability_test(test_bad_files test_bad_files.cpp bad_files.cpp)
# Which file commands the binary has is known here, from its sources: the test takes every
# one built in (and fails if --help does not list it), never guessing from the help layout.
foreach(cmd fit render)
  if("cmd_${cmd}.cpp" IN_LIST reliability_cli_sources)
    string(TOUPPER ${cmd} CMD)
    target_compile_definitions(test_bad_files PRIVATE GRANULAR_CLI_HAS_${CMD}=1)
  endif()
endforeach()
reliability_test(test_determinism test_determinism.cpp)
reliability_test(test_resume_at_end test_resume_at_end.cpp)

# Sanitizers and fuzzing: trees of their own, built and run by a test of the main build
# (labels "sanitizer"/"fuzz" and "slow"). Not inside a sanitizer tree itself.
# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the
# directory, which every test here inherits.
set_property(DIRECTORY PROPERTY LABELS reliability)

if(NOT GRANULAR_SANITIZE AND NOT GRANULAR_TSAN)
  add_test(NAME sanitizer_asan_ubsan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized_tests.sh asan ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/asan)
  add_test(NAME sanitizer_tsan_force_loop
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized_tests.sh tsan ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tsan)
  set_tests_properties(sanitizer_asan_ubsan sanitizer_tsan_force_loop PROPERTIES
    LABELS "reliability;sanitizer;slow" TIMEOUT 900)
  set(GRANULAR_FUZZ_SECONDS 30 CACHE STRING "Seconds each libFuzzer target runs in the fuzz test")
  add_test(NAME fuzz_config_and_h5md_reader
    COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz ${GRANULAR_FUZZ_SECONDS})
  set_tests_properties(fuzz_config_and_h5md_reader PROPERTIES LABELS "reliability;fuzz;slow" TIMEOUT 900)
endif()
