# libFuzzer targets (clang from Debian: CC=clang CXX=clang++), a project of its own so that
# the main build (GCC, Release) can configure and run it as a test (run_fuzz.sh):
#   fuzz_config  the TOML config loader, parse_config(text, source, overrides)
#   fuzz_h5md    the H5MD reader on arbitrary bytes (seeded with files the simulator wrote)
# Only the documented errors may come out: ConfigError, h5::Error. Anything else (another
# exception, a crash, an ASan/UBSan report, a hang) is a finding.
cmake_minimum_required(VERSION 3.25)
project(granular_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(GRANULAR_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_compile_options(-g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=fuzzer,address,undefined)

add_executable(fuzz_config fuzz_config.cpp ${GRANULAR_SOURCE}/sim/config/config.cpp)
target_include_directories(fuzz_config PRIVATE ${GRANULAR_SOURCE})
target_link_libraries(fuzz_config PRIVATE PkgConfig::TOMLPP fmt::fmt)

add_executable(fuzz_h5md fuzz_h5md.cpp ${GRANULAR_SOURCE}/sim/io/h5.cpp ${GRANULAR_SOURCE}/sim/io/h5md.cpp)
target_include_directories(fuzz_h5md PRIVATE ${GRANULAR_SOURCE}/sim/io ${HDF5_INCLUDE_DIRS})
target_link_libraries(fuzz_h5md PRIVATE ${HDF5_C_LIBRARIES})
