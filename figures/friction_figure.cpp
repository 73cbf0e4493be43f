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
  std::vector<int> colours;
  ColourScale scale{labels::mu, {}, {}};
  for (std::size_t k = 0; k < mus.size(); ++k) {
    colours.push_back(cv.sequential(k, mus.size()));
    scale.texts.push_back(fmt::format("{:g}", mus[k]));
  }
  scale.colours = colours;
  cv.key({{"solid branch", 1, 0, 0}, {"liquid branch", 1, 4, 0}, {"solid-branch level", 1, -1, 2}}, &scale);
  cv.panel(linear_axis(phis, "area fraction " + labels::phi), linear_axis(ratios, "S / P", units::none, 0.1));
  for (std::size_t k = 0; k < mus.size(); ++k) {
    for (bool liquid : {false, true}) {
      std::vector<double> px, py, pe;
      for (const auto& f : r.friction)
        if (f.mu == mus[k] && (f.branch == analysis::Branch::liquid) == liquid)
          px.push_back(f.phi), py.push_back(f.ratio.value), pe.push_back(f.ratio.error);
      cv.points(fmt::format("mu={:g} {}", mus[k], liquid ? "liquid" : "solid"), px, py, pe, colours[k], liquid ? 4 : 0);
    }
  }
  double lo = phis.front(), hi = phis.front();
  for (double p : phis) lo = std::min(lo, p), hi = std::max(hi, p);
  for (const auto& level : r.friction_solid)
    if (level.branch == analysis::Branch::solid)
      cv.line(fmt::format("mu={:g} solid-branch level", level.mu), {lo, hi}, {level.mean.value, level.mean.value},
              colours[labels::index_of(mus, level.mu)], 2, 1);
  cv.write_table(caption(FigureKind::friction));
}

}  // namespace granular::figures
