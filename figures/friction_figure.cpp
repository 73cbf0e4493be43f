// The macroscopic friction coefficient S / P at the smallest rate of each flow curve against
// phi (paper Figs. 13-15): one colour per mu, filled markers for the solid branch, open ones
// for the liquid branch, and the solid-branch level (weighted mean over phi) as a dashed line.
#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

void draw_friction(const FitReport& r, const std::string& path, FigureSize size) {
  if (r.friction.empty()) throw NoFigureData("no flow curves to take S / P from");
  std::vector<double> mus, phis, ratios;
  for (const auto& f : r.friction) mus.push_back(f.mu), phis.push_back(f.phi), ratios.push_back(f.ratio.value);
  mus = labels::distinct(mus);
  Canvas cv(path, size);
  cv.panel(linear_axis(phis, "area fraction " + labels::phi), linear_axis(ratios, "S / P", 0.1),
           "macroscopic friction coefficient");
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < mus.size(); ++k) {
    for (bool liquid : {false, true}) {
      std::vector<double> px, py, pe;
      for (const auto& f : r.friction)
        if (f.mu == mus[k] && (f.branch == analysis::Branch::liquid) == liquid)
          px.push_back(f.phi), py.push_back(f.ratio.value), pe.push_back(f.ratio.error);
      cv.points(px, py, pe, Canvas::colour(k), liquid ? 4 : 0);
    }
    legend.push_back({labels::mu_is(mus[k]), Canvas::colour(k), 0, 0});
  }
  double lo = phis.front(), hi = phis.front();
  for (double p : phis) lo = std::min(lo, p), hi = std::max(hi, p);
  for (const auto& level : r.friction_solid)
    if (level.branch == analysis::Branch::solid)
      cv.line({lo, hi}, {level.mean.value, level.mean.value}, Canvas::colour(labels::index_of(mus, level.mu)), 2, 1);
  legend.push_back({"solid branch", 1, 0, 0});
  legend.push_back({"liquid branch", 1, 4, 0});
  cv.legend(legend, true, true);
}

}  // namespace granular::figures
