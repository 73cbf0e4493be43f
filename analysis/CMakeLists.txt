# The analysis toolkit: H5MD run files in, the paper's numbers with error bars out.
# It reads files through the file-format layer only (granular_h5md), never the simulator.
find_package(Ceres REQUIRED)

add_library(granular_analysis STATIC
  run_reader.cpp
  run_set.cpp
  flow_curves.cpp
  hysteresis.cpp
  jammed_fraction.cpp
  fit_support.cpp
  collapse_quality.cpp
  solid_collapse.cpp
  liquid_collapse.cpp
  low_shear.cpp
  fit_json.cpp
  fit_markdown.cpp
  run_fit.cpp)
# Headers are included as "analysis/<name>.hpp".
target_include_directories(granular_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(granular_analysis
  PUBLIC granular_h5md granular_stats Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres fmt::fmt PkgConfig::TOMLPP)
