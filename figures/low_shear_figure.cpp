// The low-shear limits of S by the paper's three methods (paper Fig. 7): SL at its smallest
// rate, QS (mean over samples), SC (stress control), against phi, one panel per mu.
#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

void draw_low_shear(const FitReport& r, const std::string& path, FigureSize size) {
  std::vector<double> mus, phis, S;
  for (const auto& l : r.low_shear)
    for (const auto* m : {&l.SL, &l.QS, &l.SC})
      if (*m && (*m)->S.value > 0) mus.push_back(l.mu), phis.push_back(l.phi), S.push_back((*m)->S.value);
  if (S.empty()) throw NoFigureData("no low-shear limits with S > 0");
  mus = labels::distinct(mus);
  const Axis x = linear_axis(phis, "area fraction " + labels::phi), y = log_axis(S, "shear stress S", units::stress);
  auto [cols, rows] = panel_grid(mus.size());
  Canvas cv(path, size, cols, rows, int(mus.size()));
  using Field = std::optional<analysis::MethodLimit> analysis::LowShearLimit::*;
  struct Method {
    const char *name, *series;
    Field field;
    int colour, symbol;
  };
  const Method methods[] = {{"SL (smallest rate)", "SL", &analysis::LowShearLimit::SL, 2, 0},
                            {"QS", "QS", &analysis::LowShearLimit::QS, 3, 5},
                            {"SC", "SC", &analysis::LowShearLimit::SC, 4, 6}};
  std::vector<LegendEntry> legend;
  for (const auto& method : methods)  // only the methods the run set has
    for (const auto& l : r.low_shear)
      if (l.*(method.field)) {
        legend.push_back({method.name, method.colour, method.symbol, 0});
        break;
      }
  cv.key(legend);
  for (double m : mus) {
    cv.panel(x, y, labels::mu_is(m));
    for (const auto& method : methods) {
      std::vector<double> px, py, pe;
      for (const auto& l : r.low_shear)
        if (l.mu == m)
          if (const auto& v = l.*(method.field)) px.push_back(l.phi), py.push_back(v->S.value), pe.push_back(v->S.error);
      if (px.empty()) continue;
      cv.points(method.series, px, py, pe, method.colour, method.symbol);
    }
  }
  cv.write_table(caption(FigureKind::low_shear));
}

}  // namespace granular::figures
