// Flow curves S(rate), one panel per mu, one colour per phi (viridis: dark low phi, light
// high phi, the scale in the legend); the solid branch (decreasing rate) solid with filled
// markers, the liquid branch (increasing rate) dashed with open ones, constant-rate SL runs
// dotted. The paper's Figs. 2-5.
#include "figures/figures.hpp"
#include "figures/labels.hpp"

#include <map>
#include <string>

namespace granular::figures {

void draw_flow_curves(const FitReport& r, const std::string& path, FigureSize size) {
  if (r.flow_curves.empty()) throw NoFigureData("no flow curves (no SL or sweep runs in the run set)");
  std::vector<double> mus, phis, rates, S;
  for (const auto& c : r.flow_curves) {
    mus.push_back(c.mu);
    phis.push_back(c.phi);
    for (const auto& p : c.points) rates.push_back(p.rate), S.push_back(p.S.value);
  }
  mus = labels::distinct(mus);
  phis = labels::distinct(phis);
  const Axis x = log_axis(rates, "shear rate " + labels::rate, units::rate),
             y = log_axis(S, "shear stress S", units::stress);
  auto [cols, rows] = panel_grid(mus.size());
  Canvas cv(path, size, cols, rows, int(mus.size()));
  std::vector<int> colours;
  for (std::size_t k = 0; k < phis.size(); ++k) colours.push_back(cv.sequential(k, phis.size()));
  // One key for every panel: the branches, and the colour scale of every phi of the figure.
  ColourScale scale{labels::phi, {}, colours};
  for (double p : phis) scale.texts.push_back(fmt::format("{:.4g}", p));
  cv.key({{"solid branch", 1, 0, 1}, {"liquid branch", 1, 4, 2}}, &scale);
  for (double m : mus) {
    cv.panel(x, y, labels::mu_is(m));
    for (const auto& c : r.flow_curves) {
      if (c.mu != m) continue;
      const int colour = colours[labels::index_of(phis, c.phi)];
      const bool liquid = c.branch == analysis::Branch::liquid;
      const int style = c.branch == analysis::Branch::solid ? 1 : liquid ? 2 : 3;
      const std::string series = fmt::format("phi={:g} {}", c.phi, analysis::name_of(c.branch));
      // One line per run file: samples at one (mu, phi) are separate sweeps, and a line
      // through all of them would zig-zag between samples at each rate.
      std::map<std::string, std::vector<const analysis::StatePoint*>> by_file;
      for (const auto& p : c.points) by_file[p.file].push_back(&p);
      for (const auto& [file, pts] : by_file) {
        std::vector<double> cx, cy, ce;
        for (const auto* p : pts) cx.push_back(p->rate), cy.push_back(p->S.value), ce.push_back(p->S.error);
        cv.line(series, cx, cy, colour, style);
        cv.points(series, cx, cy, ce, colour, liquid ? 4 : 0);
      }
    }
  }
  cv.write_table(caption(FigureKind::flow_curves));
}

}  // namespace granular::figures
