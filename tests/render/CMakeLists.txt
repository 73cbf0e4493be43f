if(NOT TARGET granular_render)
  return()
endif()

# CPU side: momenta, boundary images, snapshot reading (no OpenGL).
add_executable(test_render_physics test_render_physics.cpp)
target_link_libraries(test_render_physics granular_render granular_test_main)
gtest_discover_tests(test_render_physics)

# Pixels, golden image and both backends (OSMesa and EGL surfaceless, llvmpipe).
add_executable(test_render_pixels test_render_pixels.cpp test_render_golden.cpp)
target_link_libraries(test_render_pixels granular_render granular_test_main)
target_compile_definitions(test_render_pixels PRIVATE
  GRANULAR_RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_render_pixels)

# The `granular render` subcommand itself (cli/cmd_render.cpp): errors, --all, --panel.
add_executable(test_render_cli test_render_cli.cpp ${CMAKE_SOURCE_DIR}/cli/cmd_render.cpp)
target_include_directories(test_render_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli)
target_link_libraries(test_render_cli granular_render CLI11::CLI11 granular_test_main)
gtest_discover_tests(test_render_cli)

# Labels "unit;render". gtest_discover_tests(... PROPERTIES LABELS "unit;render") keeps only
# the first label on CMake 3.25 (the list is split into separate words in the generated
# set_tests_properties), so the labels are set here, after the discovered tests are loaded.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/render_labels.cmake [=[
foreach(t IN LISTS test_render_physics_TESTS test_render_pixels_TESTS test_render_cli_TESTS)
  set_tests_properties(${t} PROPERTIES LABELS "unit;render")
endforeach()
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/render_labels.cmake)
