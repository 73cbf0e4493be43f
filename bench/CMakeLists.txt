# granular_bench: the simulator loop alone (no file output) on a config's state, timed, with
# the bytes per particle that the state, the neighbour list and the contact history hold.
# bench/lammps_compare.py drives it and `granular run` side by side with LAMMPS.
add_executable(granular_bench sim_bench.cpp)
target_link_libraries(granular_bench PRIVATE granular_sim CLI11::CLI11)
set_target_properties(granular_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
