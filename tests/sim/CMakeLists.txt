# Physics tests of the simulator core (MODEL.md sections 1-3 and 5). One executable per topic;
# reference_forces.hpp is the plain O(N^2) force routine the fast kernel must match.
include(GoogleTest)
function(granular_sim_test name source)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    return()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} granular_sim GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "unit;physics")
endfunction()
granular_sim_test(test_sim_collision test_sim_collision.cpp)
granular_sim_test(test_sim_friction test_sim_friction.cpp)
granular_sim_test(test_sim_momentum test_sim_momentum.cpp)
granular_sim_test(test_sim_kernel test_sim_kernel.cpp)
granular_sim_test(test_sim_lees_edwards test_sim_lees_edwards.cpp)
granular_sim_test(test_sim_sllod test_sim_sllod.cpp)
granular_sim_test(test_sim_observables test_sim_observables.cpp)
granular_sim_test(test_sim_block_average test_sim_block_average.cpp)
granular_sim_test(test_sim_initial_state test_sim_initial_state.cpp)
granular_sim_test(test_sim_config test_config.cpp)

# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the directory.
set_property(DIRECTORY PROPERTY LABELS unit physics)
