# The figure layer's tests. Labels as a directory property (a list given in PROPERTIES keeps
# only its first element): every test here is "figures", plus "unit" or "pipeline" (the tiny scale end to end, seconds).
set_property(DIRECTORY PROPERTY LABELS figures)
find_package(PNG REQUIRED)
add_executable(test_figures test_figures.cpp test_figure_files.cpp test_figure_kinds.cpp test_scale_analysis.cpp)
target_include_directories(test_figures PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis)
target_link_libraries(test_figures granular_figures granular_h5md PNG::PNG granular_test_main)
gtest_discover_tests(test_figures PROPERTIES LABELS unit)

# The pipeline end to end with the real binary (the tiny scale, seconds): label pipeline;figures.
if(TARGET granular)
  add_executable(test_paper_tiny test_paper_tiny.cpp)
  target_include_directories(test_paper_tiny PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis)
  target_link_libraries(test_paper_tiny granular_figures granular_h5md PNG::PNG granular_test_main)
  target_compile_definitions(test_paper_tiny PRIVATE GRANULAR_BINARY="$<TARGET_FILE:granular>")
  add_dependencies(test_paper_tiny granular)
  gtest_discover_tests(test_paper_tiny PROPERTIES LABELS pipeline TIMEOUT 600 DISCOVERY_TIMEOUT 60)
endif()
