# The `granular` binary: cli/main.cpp plus one cmd_<name>.cpp per subcommand. Subcommands of
# optional parts (analysis, render, farm, ...) are compiled in when their library is built.
set(GRANULAR_CLI_SOURCES main.cpp cmd_run.cpp cmd_config.cpp cmd_export.cpp)
set(GRANULAR_CLI_LIBS granular_sim CLI11::CLI11)
set(GRANULAR_CLI_DEFS "")
# name of the subcommand ; library target providing it
foreach(pair "fit;granular_analysis" "figure;granular_figures" "paper;granular_figures"
             "render;granular_render" "plan;granular_farm" "sweep;granular_farm")
  list(GET pair 0 cmd)
  list(GET pair 1 lib)
  if(TARGET ${lib} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cpp)
    list(APPEND GRANULAR_CLI_SOURCES cmd_${cmd}.cpp)
    list(APPEND GRANULAR_CLI_LIBS ${lib})
    string(TOUPPER ${cmd} CMD)
    list(APPEND GRANULAR_CLI_DEFS GRANULAR_HAS_${CMD})
  endif()
endforeach()
list(REMOVE_DUPLICATES GRANULAR_CLI_LIBS)
add_executable(granular ${GRANULAR_CLI_SOURCES})
target_include_directories(granular PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granular PRIVATE ${GRANULAR_CLI_LIBS})
target_compile_definitions(granular PRIVATE ${GRANULAR_CLI_DEFS})
# The binary sits at build/granular, as the README shows.
set_target_properties(granular PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
