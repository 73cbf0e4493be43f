add_executable(test_analysis
  test_block_average.cpp
  test_hysteresis.cpp
  test_jammed_fraction.cpp
  test_collapse_quality.cpp
  test_solid_collapse.cpp
  test_liquid_collapse.cpp
  test_low_shear.cpp
  test_run_fit.cpp
  test_coverage.cpp)
target_link_libraries(test_analysis granular_analysis granular_h5md granular_test_main)
gtest_discover_tests(test_analysis PROPERTIES LABELS "unit;analysis")

# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the directory.
set_property(DIRECTORY PROPERTY LABELS unit analysis)

# A user's plain runs made by the simulator, then fitted (the test links the simulator; the
# analysis library itself does not).
add_executable(test_analysis_plain_runs test_plain_runs.cpp)
target_link_libraries(test_analysis_plain_runs granular_analysis granular_sim granular_test_main)
gtest_discover_tests(test_analysis_plain_runs PROPERTIES LABELS "unit;analysis")

# docs/VALIDATION.md's tables come from the committed fit.json (docs/validation/tables.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME ValidationTables COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_validation_tables.py)
  set_tests_properties(ValidationTables PROPERTIES LABELS "unit;analysis")
endif()
