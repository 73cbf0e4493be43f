# Each part's tests live in their own folder; ctest labels: unit, physics, io, slow.
include(GoogleTest)
# Every test program's main(): a scratch directory of its own per process (support/test_main.cpp).
add_library(granular_test_main STATIC support/test_main.cpp)
target_link_libraries(granular_test_main PUBLIC GTest::gtest)
foreach(part io sim energy protocol analysis render farm figures cli reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt AND NOT part IN_LIST GRANULAR_SKIP_PARTS)
    add_subdirectory(${part})
  endif()
endforeach()
