# Header-only statistics shared by the simulator's run summary and the analysis toolkit
# (neither depends on the other's internals).
add_library(granular_stats INTERFACE)
target_include_directories(granular_stats INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
