add_executable(test_io test_h5md_roundtrip.cpp test_h5_claims.cpp)
target_link_libraries(test_io granular_h5md granular_test_main)
gtest_discover_tests(test_io PROPERTIES LABELS "unit;io")

add_executable(test_restart test_restart.cpp)
target_link_libraries(test_restart granular_sim granular_test_main)
gtest_discover_tests(test_restart PROPERTIES LABELS "io;physics")

# Commits that cost their own size (issue 27): counted, killed at every stage, an open reader.
add_executable(test_commit_cost test_commit_cost.cpp)
target_link_libraries(test_commit_cost granular_h5md granular_test_main)
gtest_discover_tests(test_commit_cost PROPERTIES LABELS "io" ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)

# `granular run` with snapshots on, SIGKILLed after observed commits; an old-format file.
add_executable(test_commit_kill test_commit_kill.cpp)
target_link_libraries(test_commit_kill granular_h5md granular_test_main)
target_compile_definitions(test_commit_kill PRIVATE GRANULAR_EXE="$<TARGET_FILE:granular>"
                           IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_commit_kill granular)
gtest_discover_tests(test_commit_kill PROPERTIES LABELS "io")

# Other tools read our files (Debian python3-h5py, python3-ase, hdf5-tools, lammps).
add_test(NAME interop_h5py_ase_lammps
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_interop.py $<TARGET_FILE:granular>
          ${CMAKE_CURRENT_BINARY_DIR}/interop)
set_tests_properties(interop_h5py_ase_lammps PROPERTIES LABELS "io")

# gtest_discover_tests keeps only the first item of a LABELS list (CMake 3.25): label the directory.
set_property(DIRECTORY PROPERTY LABELS unit io)
