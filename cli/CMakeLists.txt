add_executable(granular main.cpp)
target_link_libraries(granular granular_sim)
