// The jammed fraction f(phi) per mu with its fitted step Phi((phi - phi_C) / w) (docs/MODEL.md 6;
// paper Figs. 6, 10). Error bars: the binomial standard error sqrt(f (1 - f) / n).
#include <cmath>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

void draw_jammed_fraction(const FitReport& r, const std::string& path, FigureSize size) {
  std::vector<double> phis;
  for (const auto& j : r.jammed)
    for (const auto& p : j.points) phis.push_back(p.phi);
  if (phis.empty()) throw NoFigureData("no quasi-static samples in the run set");
  Axis x = linear_axis(phis, "area fraction " + labels::phi);
  Canvas cv(path, size);
  std::vector<LegendEntry> legend;
  std::vector<int> colours;
  for (std::size_t m = 0; m < r.jammed.size(); ++m) {
    const auto& j = r.jammed[m];
    colours.push_back(cv.sequential(m, r.jammed.size()));
    std::string text = labels::mu_is(j.mu);
    if (j.phi_C) text += fmt::format(", {}_C = {:.4f}", labels::phi, j.phi_C->value);
    legend.push_back({text, colours[m], Canvas::symbol(m), j.phi_C ? 1 : 0});
  }
  cv.key(legend);
  cv.panel(x, {-0.05, 1.05, false, "jammed fraction f"});
  for (std::size_t m = 0; m < r.jammed.size(); ++m) {
    const auto& j = r.jammed[m];
    const int colour = colours[m];
    const std::string series = fmt::format("mu={:g}", j.mu);
    std::vector<double> px, py, pe;
    for (const auto& p : j.points) {
      const double f = p.f();
      px.push_back(p.phi), py.push_back(f), pe.push_back(p.samples > 0 ? std::sqrt(f * (1 - f) / p.samples) : 0.0);
    }
    cv.points(series + " f", px, py, pe, colour, Canvas::symbol(m));
    if (j.phi_C) {
      std::vector<double> lx, ly;
      if (j.width && j.width->value > 0) {
        for (int i = 0; i <= 200; ++i) {
          const double phi = x.min + (x.max - x.min) * i / 200.0;
          lx.push_back(phi), ly.push_back(0.5 * (1 + std::erf((phi - j.phi_C->value) / (j.width->value * std::sqrt(2.0)))));
        }
      } else {  // unresolved step: phi_C is the middle of the gap (jammed_fraction.hpp)
        lx = {x.min, j.phi_C->value, j.phi_C->value, x.max};
        ly = {0, 0, 1, 1};
      }
      cv.line(series + " fitted step", lx, ly, colour, 1);
    }
  }
  cv.line("f=1/2", {x.min, x.max}, {0.5, 0.5}, 10, 3, 1);
  cv.write_table(caption(FigureKind::jammed_fraction));
}

}  // namespace granular::figures
