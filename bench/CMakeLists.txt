# granular_bench: the simulator loop alone (no file output) on a config's state, timed, with
# the bytes per particle that the state, the neighbour list and the contact history hold.
# bench/lammps_compare.py drives it and `granular run` side by side with LAMMPS.
add_executable(granular_bench sim_bench.cpp)
target_link_libraries(granular_bench PRIVATE granular_sim CLI11::CLI11)
set_target_properties(granular_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# granular_output_bench: the cost of a commit at frame 10 and at frame 1000 (issue 27);
# bench/output_share.sh: the share of a run's time spent on output at N = 8000.
add_executable(granular_output_bench output_bench.cpp)
target_link_libraries(granular_output_bench PRIVATE granular_h5md)
target_include_directories(granular_output_bench PRIVATE ${CMAKE_SOURCE_DIR})
set_target_properties(granular_output_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
