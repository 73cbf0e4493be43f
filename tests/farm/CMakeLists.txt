# Tests of the sweep farm (label "farm"): plan expansion and validation, cost rules and the
# manifest in-process; the local pool and the MPI farm end to end with the real binary.
add_executable(farm_unit_tests plan_test.cpp cost_test.cpp manifest_test.cpp)
target_link_libraries(farm_unit_tests PRIVATE granular_farm GTest::gtest_main)
target_compile_definitions(farm_unit_tests PRIVATE FARM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(farm_unit_tests PROPERTIES LABELS "unit;farm")

# The end-to-end tests run `granular sweep`: the real binary once cli/ builds cmd_sweep.cpp,
# until then a test build of the same subcommands.
get_target_property(farm_cli_sources granular SOURCES)
if("cmd_sweep.cpp" IN_LIST farm_cli_sources)
  set(farm_exe granular)
else()
  add_executable(granular_farm_cli farm_cli_main.cpp ${CMAKE_SOURCE_DIR}/cli/cmd_run.cpp
    ${CMAKE_SOURCE_DIR}/cli/cmd_plan.cpp ${CMAKE_SOURCE_DIR}/cli/cmd_sweep.cpp)
  target_include_directories(granular_farm_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli)
  target_link_libraries(granular_farm_cli PRIVATE granular_farm CLI11::CLI11)
  set(farm_exe granular_farm_cli)
endif()
find_program(FARM_MPIRUN NAMES mpirun mpiexec)
add_executable(farm_sweep_tests sweep_test.cpp)
add_dependencies(farm_sweep_tests ${farm_exe})
target_link_libraries(farm_sweep_tests PRIVATE granular_farm GTest::gtest_main)
target_compile_definitions(farm_sweep_tests PRIVATE
  FARM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}" FARM_GRANULAR_EXE="$<TARGET_FILE:${farm_exe}>"
  FARM_MPIRUN="$<$<BOOL:${GRANULAR_FARM_HAVE_MPI}>:${FARM_MPIRUN}>")
gtest_discover_tests(farm_sweep_tests PROPERTIES LABELS "unit;farm" DISCOVERY_TIMEOUT 30)
