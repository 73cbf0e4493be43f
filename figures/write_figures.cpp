#include <cmath>
#include <filesystem>

#include "figures/figures.hpp"

namespace granular::figures {

std::pair<int, int> panel_grid(std::size_t n) {
  if (n <= 1) return {1, 1};
  const int cols = n <= 4 ? 2 : 3;
  return {cols, int((n + cols - 1) / cols)};
}

void write_figure(FigureKind kind, const FitReport& r, const std::string& path, FigureSize size) {
  device_for(path);  // reject an unknown extension before any drawing
  switch (kind) {
    case FigureKind::flow_curves: return draw_flow_curves(r, path, size);
    case FigureKind::jammed_fraction: return draw_jammed_fraction(r, path, size);
    case FigureKind::phase_diagram: return draw_phase_diagram(r, path, size);
    case FigureKind::solid_collapse: return draw_solid_collapse(r, path, size);
    case FigureKind::coordination: return draw_coordination(r, path, size);
    case FigureKind::liquid_collapse: return draw_liquid_collapse(r, path, size);
    case FigureKind::low_shear: return draw_low_shear(r, path, size);
    case FigureKind::friction: return draw_friction(r, path, size);
  }
}

WrittenFigures write_all_figures(const FitReport& r, const std::string& dir, FigureSize size,
                                 const std::vector<std::string>& extensions) {
  std::filesystem::create_directories(dir);
  WrittenFigures out;
  for (FigureKind k : all_figure_kinds()) {
    const auto stem = std::filesystem::path(dir) / file_stem(k);
    try {
      for (const auto& ext : extensions) {
        const std::string path = stem.string() + "." + ext;
        write_figure(k, r, path, size);
        out.files.push_back(path);
      }
    } catch (const NoFigureData& e) {
      out.skipped.emplace_back(cli_name(k), e.what());
      // A figure of an earlier fit would be embedded as if current.
      for (const char* ext : {".png", ".pdf", ".svg", ".csv"}) std::filesystem::remove(stem.string() + ext);
    }
  }
  return out;
}

}  // namespace granular::figures
