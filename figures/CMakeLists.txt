# The figure layer: the paper's figures drawn with PLplot from a FitReport (analysis/run_fit.hpp),
# and the end-to-end `granular paper` pipeline (plan -> farm -> fit -> figures).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

add_library(granular_figures STATIC
  canvas.cpp
  figure_kind.cpp
  flow_curves_figure.cpp
  jammed_fraction_figure.cpp
  phase_diagram_figure.cpp
  solid_collapse_figure.cpp
  coordination_figure.cpp
  liquid_collapse_figure.cpp
  low_shear_figure.cpp
  friction_figure.cpp
  write_figures.cpp
  fit_report.cpp
  paper.cpp)
target_include_directories(granular_figures PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granular_figures PUBLIC granular_analysis PRIVATE PkgConfig::PLPLOT PkgConfig::TOMLPP fmt::fmt)
# The plans of `granular paper --scale` (overridable with --plans).
target_compile_definitions(granular_figures PRIVATE GRANULAR_PAPER_PLANS="${CMAKE_SOURCE_DIR}/data/paper")
if(TARGET granular_farm)
  target_link_libraries(granular_figures PUBLIC granular_farm)
  target_compile_definitions(granular_figures PUBLIC GRANULAR_FIGURES_HAVE_FARM=1)
endif()
