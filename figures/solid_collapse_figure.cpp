// The solid-branch collapse (docs/MODEL.md 6; paper Fig. 8): S / A(mu) and P against
// phi - phi_S(mu) on log axes, one colour per mu, with the fitted power law c x^beta.
#include <cmath>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

namespace {
const analysis::SolidPerMu* find(const analysis::SolidCollapseFit& f, double mu) {
  for (const auto& m : f.per_mu)
    if (m.mu == mu) return &m;
  return nullptr;
}
}  // namespace

void draw_solid_collapse(const FitReport& r, const std::string& path, FigureSize size) {
  const auto& f = r.solid;
  if (f.failure) throw NoFigureData("solid-branch collapse not fitted: " + *f.failure);
  if (f.points.empty()) throw NoFigureData("no solid-branch points");
  std::vector<double> xs, ss, ps;
  for (const auto& p : f.points)
    if (const auto* m = find(f, p.mu)) {
      const double A = m->A ? m->A->value : 1.0;
      xs.push_back(p.phi - m->phi_S.value), ss.push_back(p.S.value / A), ps.push_back(p.P.value);
    }
  Axis x = log_axis(xs, labels::phi + " - " + labels::phi + "_S(" + labels::mu + ")");
  Canvas cv(path, size, 2, 1);
  std::vector<int> colours;
  for (std::size_t k = 0; k < f.per_mu.size(); ++k) colours.push_back(cv.sequential(k, f.per_mu.size()));
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < f.per_mu.size(); ++k)
    legend.push_back({labels::mu_is(f.per_mu[k].mu), colours[k], Canvas::symbol(k), 0});
  legend.push_back({fmt::format("S/A: {:.3g} x^{:.2f}", f.c_S.value, f.beta.value), 1, -1, 2});
  legend.push_back({fmt::format("P: {:.3g} x^{:.2f}", f.c_P.value, f.beta.value), 1, -1, 2});
  cv.key(legend);
  for (int which = 0; which < 2; ++which) {
    const bool S = which == 0;
    const double c = S ? f.c_S.value : f.c_P.value;
    cv.panel(x, log_axis(S ? ss : ps, S ? "S / A(" + labels::mu + ")" : "P", units::stress),
             S ? "solid branch: S / A" : "solid branch: P");
    for (std::size_t k = 0; k < f.per_mu.size(); ++k) {
      const auto& m = f.per_mu[k];
      const double A = m.A ? m.A->value : 1.0;
      std::vector<double> px, py, pe;
      for (const auto& p : f.points)
        if (p.mu == m.mu) {
          px.push_back(p.phi - m.phi_S.value);
          py.push_back(S ? p.S.value / A : p.P.value);
          pe.push_back(S ? p.S.error / A : p.P.error);
        }
      cv.points(fmt::format("mu={:g}", m.mu), px, py, pe, colours[k], Canvas::symbol(k));
    }
    std::vector<double> lx, ly;
    for (int i = 0; i <= 50; ++i) {
      const double t = std::log10(x.min) + (std::log10(x.max) - std::log10(x.min)) * i / 50.0;
      lx.push_back(std::pow(10.0, t)), ly.push_back(c * std::pow(lx.back(), f.beta.value));
    }
    cv.line("fit c x^beta", lx, ly, 1, 2, 1.5);
  }
  cv.write_table(caption(FigureKind::solid_collapse));
}

}  // namespace granular::figures
