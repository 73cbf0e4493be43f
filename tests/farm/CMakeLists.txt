# Tests of the sweep farm (label "farm"): plan expansion and validation, cost rules and the
# manifest in-process; the local pool and the MPI farm end to end with the real binary.
# Labels "unit;farm" for every test here (a list in gtest_discover_tests' PROPERTIES keeps
# only its first item with CMake 3.25).
set_property(DIRECTORY PROPERTY LABELS unit farm)
add_executable(farm_unit_tests plan_test.cpp cost_test.cpp manifest_test.cpp ledger_test.cpp)
target_link_libraries(farm_unit_tests PRIVATE granular_farm granular_test_main)
target_compile_definitions(farm_unit_tests PRIVATE FARM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(farm_unit_tests PROPERTIES LABELS "farm")

# The end-to-end tests run the real `granular sweep` (cli/ builds it with granular_farm).
set(farm_exe granular)
find_program(FARM_MPIRUN NAMES mpirun mpiexec)
add_executable(farm_sweep_tests sweep_test.cpp)
add_dependencies(farm_sweep_tests ${farm_exe})
target_link_libraries(farm_sweep_tests PRIVATE granular_farm granular_test_main)
target_compile_definitions(farm_sweep_tests PRIVATE
  FARM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}" FARM_GRANULAR_EXE="$<TARGET_FILE:${farm_exe}>"
  FARM_MPIRUN="$<$<BOOL:${GRANULAR_FARM_HAVE_MPI}>:${FARM_MPIRUN}>"
  FARM_HOLD_SHIM="$<TARGET_FILE:granular_hold>")
# The hold shim of tests/reliability holds a run at a commit the test chose (docs/RELIABILITY.md);
# built here when that part is skipped.
if("reliability" IN_LIST GRANULAR_SKIP_PARTS)
  add_library(granular_hold MODULE ${CMAKE_CURRENT_SOURCE_DIR}/../reliability/hold_shim.c)
  target_link_libraries(granular_hold PRIVATE ${CMAKE_DL_LIBS})
endif()
add_dependencies(farm_sweep_tests granular_hold)
gtest_discover_tests(farm_sweep_tests PROPERTIES LABELS "farm" DISCOVERY_TIMEOUT 30)
