# The sweep farm: plan files (grid over a base config), the manifest DIR/sweep.json, and the
# runners that execute a plan's runs, with a local pool of worker processes or over MPI ranks.
add_library(granular_farm STATIC plan.cpp cost.cpp manifest.cpp ledger.cpp worker.cpp farm.cpp local_pool.cpp mpi_farm.cpp)
target_include_directories(granular_farm PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granular_farm PUBLIC granular_sim nlohmann_json::nlohmann_json PkgConfig::TOMLPP fmt::fmt)

# MPI is optional: without it `granular sweep` runs its local pool only.
if(GRANULAR_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(granular_farm PUBLIC MPI::MPI_CXX)
  target_compile_definitions(granular_farm PUBLIC GRANULAR_HAVE_MPI=1)
  message(STATUS "granular: MPI task farm enabled (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "granular: MPI not found; `granular sweep` will run locally only")
endif()
# For tests/farm (which runs the MPI farm under mpirun only in an MPI build).
set(GRANULAR_FARM_HAVE_MPI ${MPI_CXX_FOUND} CACHE INTERNAL "granular_farm was built with MPI")
