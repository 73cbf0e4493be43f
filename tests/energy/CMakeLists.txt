add_executable(test_energy_balance test_energy_balance.cpp)
target_link_libraries(test_energy_balance granular_sim granular_test_main)
gtest_discover_tests(test_energy_balance PROPERTIES LABELS "physics")

# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the directory.
set_property(DIRECTORY PROPERTY LABELS physics)
