// Coordination number on the solid branch (docs/MODEL.md 6; paper Fig. 11): Z - Z_c(mu) against
// phi - phi_S(mu) on log axes with the fitted d x^zeta.
#include <cmath>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

void draw_coordination(const FitReport& r, const std::string& path, FigureSize size) {
  const auto& f = r.solid;
  if (f.failure) throw NoFigureData("solid-branch collapse not fitted: " + *f.failure);
  if (!f.d || !f.zeta) throw NoFigureData("no coordination numbers fitted (Z_c, d, zeta absent)");
  std::vector<double> xs, zs;
  for (const auto& m : f.per_mu)
    if (m.Z_c)
      for (const auto& p : f.points)
        if (p.mu == m.mu && p.Z.error > 0) xs.push_back(p.phi - m.phi_S.value), zs.push_back(p.Z.value - m.Z_c->value);
  if (xs.empty()) throw NoFigureData("no solid-branch points with a coordination number");
  Axis x = log_axis(xs, labels::phi + " - " + labels::phi + "_S(" + labels::mu + ")");
  Canvas cv(path, size);
  std::vector<LegendEntry> legend;
  std::vector<int> colours;
  for (std::size_t k = 0; k < f.per_mu.size(); ++k) {
    colours.push_back(cv.sequential(k, f.per_mu.size()));
    if (f.per_mu[k].Z_c)
      legend.push_back({fmt::format("{}, Z_c = {:.3f}", labels::mu_is(f.per_mu[k].mu), f.per_mu[k].Z_c->value),
                        colours[k], Canvas::symbol(k), 0});
  }
  legend.push_back({fmt::format("{:.3g} x^{:.2f}", f.d->value, f.zeta->value), 1, -1, 2});
  cv.key(legend);
  cv.panel(x, log_axis(zs, "Z - Z_c(" + labels::mu + ")"));
  for (std::size_t k = 0; k < f.per_mu.size(); ++k) {
    const auto& m = f.per_mu[k];
    if (!m.Z_c) continue;
    std::vector<double> px, py, pe;
    for (const auto& p : f.points)
      if (p.mu == m.mu && p.Z.error > 0)
        px.push_back(p.phi - m.phi_S.value), py.push_back(p.Z.value - m.Z_c->value), pe.push_back(p.Z.error);
    cv.points(fmt::format("mu={:g}", m.mu), px, py, pe, colours[k], Canvas::symbol(k));
  }
  std::vector<double> lx, ly;
  for (int i = 0; i <= 50; ++i) {
    const double t = std::log10(x.min) + (std::log10(x.max) - std::log10(x.min)) * i / 50.0;
    lx.push_back(std::pow(10.0, t)), ly.push_back(f.d->value * std::pow(lx.back(), f.zeta->value));
  }
  cv.line("fit d x^zeta", lx, ly, 1, 2, 1.5);
  cv.write_table(caption(FigureKind::coordination));
}

}  // namespace granular::figures
