# The file-format layer: the only code analysis/ and render/ share with sim/.
add_library(granular_h5md STATIC io/h5.cpp io/h5md.cpp io/export.cpp)
target_include_directories(granular_h5md PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io ${HDF5_INCLUDE_DIRS})
target_link_libraries(granular_h5md PUBLIC ${HDF5_C_LIBRARIES})

# The simulator: state, contact law, Lees-Edwards box, neighbour list, integrators, protocols.
file(GLOB_RECURSE GRANULAR_SIM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/neighbor/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/integrate/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/observe/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/protocol/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/output/*.cpp)
add_library(granular_sim STATIC ${GRANULAR_SIM_SOURCES})
target_include_directories(granular_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(granular_sim PUBLIC
  GRANULAR_VERSION="${PROJECT_VERSION}" GRANULAR_GIT_COMMIT="${GRANULAR_GIT_COMMIT}"
  GRANULAR_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  GRANULAR_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(granular_sim PUBLIC granular_h5md granular_stats OpenMP::OpenMP_CXX PkgConfig::TOMLPP fmt::fmt)
# The vectorised loops (contact block, SLLOD passes): sqrt without errno, no fused multiply-adds,
# and no FP traps (so both sides of a select may be computed; no value changes), so their clones
# for wider vector units give the bits of the scalar code (see contact/contact_block.cpp).
set_source_files_properties(contact/contact_block.cpp integrate/sllod.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-fno-trapping-math")
