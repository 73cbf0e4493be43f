# Protocol tests: QS, SC, the hysteresis sweep (with kill and resume) and ensembles, run
# through RunDriver + run_protocol as a user's run would be. Tests named *Slow* take longer
# than ~20 s and carry the "slow" label.
add_executable(test_protocol
  test_quasistatic.cpp test_relaxation.cpp test_stress_control.cpp test_sweep_points.cpp
  test_sweep_resume.cpp test_quasistatic_resume.cpp test_bagnold.cpp test_ensemble.cpp
  test_run_summary.cpp commit_hook.cpp)
target_link_libraries(test_protocol granular_sim granular_test_main ${CMAKE_DL_LIBS})
# Labels as a directory property: gtest_discover_tests writes a list given in PROPERTIES
# unquoted, so only its first element would become a label.
set_property(DIRECTORY PROPERTY LABELS physics protocol)
gtest_discover_tests(test_protocol TEST_FILTER "-*Slow*")
gtest_discover_tests(test_protocol TEST_FILTER "*Slow*" PROPERTIES LABELS slow)
