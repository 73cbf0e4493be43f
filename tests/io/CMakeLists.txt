add_executable(test_io test_h5md_roundtrip.cpp)
target_link_libraries(test_io granular_h5md GTest::gtest_main)
gtest_discover_tests(test_io PROPERTIES LABELS "unit;io")
