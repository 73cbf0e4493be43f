# Each part's tests live in their own folder; ctest labels: unit, physics, io, slow.
include(GoogleTest)
foreach(part io sim energy protocol analysis render farm figures cli reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt AND NOT part IN_LIST GRANULAR_SKIP_PARTS)
    add_subdirectory(${part})
  endif()
endforeach()
