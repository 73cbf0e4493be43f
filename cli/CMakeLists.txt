# The `granular` binary: cli/main.cpp plus one cmd_<name>.cpp per subcommand.
set(GRANULAR_CLI_SOURCES main.cpp cmd_run.cpp cmd_config.cpp cmd_export.cpp)
add_executable(granular ${GRANULAR_CLI_SOURCES})
target_include_directories(granular PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granular PRIVATE granular_sim CLI11::CLI11)
# The binary sits at build/granular, as the README shows.
set_target_properties(granular PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
