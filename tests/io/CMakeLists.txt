add_executable(test_io test_h5md_roundtrip.cpp test_h5_claims.cpp)
target_link_libraries(test_io granular_h5md granular_test_main)
gtest_discover_tests(test_io PROPERTIES LABELS "unit;io")

add_executable(test_restart test_restart.cpp)
target_link_libraries(test_restart granular_sim granular_test_main)
gtest_discover_tests(test_restart PROPERTIES LABELS "io;physics")

# Other tools read our files (Debian python3-h5py, python3-ase, hdf5-tools, lammps).
add_test(NAME interop_h5py_ase_lammps
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_interop.py $<TARGET_FILE:granular>
          ${CMAKE_CURRENT_BINARY_DIR}/interop)
set_tests_properties(interop_h5py_ase_lammps PROPERTIES LABELS "io")

# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the directory.
set_property(DIRECTORY PROPERTY LABELS unit io)
