// The liquid-branch (Bagnold) collapse (docs/MODEL.md 6; paper Fig. 12): S / (B_S(mu) rate^2) and
// P / (B_P(mu) rate^2) against phi_L(mu) - phi on log axes with the fitted C y^-lambda.
#include <cmath>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

namespace {
const analysis::LiquidPerMu* find(const analysis::LiquidCollapseFit& f, double mu) {
  for (const auto& m : f.per_mu)
    if (m.mu == mu) return &m;
  return nullptr;
}
}  // namespace

void draw_liquid_collapse(const FitReport& r, const std::string& path, FigureSize size) {
  const auto& f = r.liquid;
  if (f.failure) throw NoFigureData("liquid-branch collapse not fitted: " + *f.failure);
  if (f.points.empty()) throw NoFigureData("no liquid-branch points");
  auto scaled = [&](const analysis::LiquidPoint& p, bool S, double v) {
    const auto* m = find(f, p.mu);
    const auto& B = S ? m->B_S : m->B_P;
    return v / ((B ? B->value : 1.0) * p.rate * p.rate);
  };
  std::vector<double> ys, ss, ps;
  for (const auto& p : f.points)
    if (const auto* m = find(f, p.mu))
      ys.push_back(m->phi_L.value - p.phi), ss.push_back(scaled(p, true, p.S.value)), ps.push_back(scaled(p, false, p.P.value));
  Axis x = log_axis(ys, labels::phi + "_L(" + labels::mu + ") - " + labels::phi);
  Canvas cv(path, size, 2, 1);
  std::vector<int> colours;
  for (std::size_t k = 0; k < f.per_mu.size(); ++k) colours.push_back(cv.sequential(k, f.per_mu.size()));
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < f.per_mu.size(); ++k)
    legend.push_back({labels::mu_is(f.per_mu[k].mu), colours[k], Canvas::symbol(k), 0});
  legend.push_back({fmt::format("S: {:.3g} y^-{:.2f}", f.C_S.value, f.lambda.value), 1, -1, 2});
  legend.push_back({fmt::format("P: {:.3g} y^-{:.2f}", f.C_P.value, f.lambda.value), 1, -1, 2});
  cv.key(legend);
  for (int which = 0; which < 2; ++which) {
    const bool S = which == 0;
    const double C = S ? f.C_S.value : f.C_P.value;
    // S / (B rate^2) is in units of k_n / sigma_0 over rate^2 units: m / sigma_0 (docs/MODEL.md section 1).
    cv.panel(x, log_axis(S ? ss : ps, S ? "S / (B_S " + labels::rate + "²)" : "P / (B_P " + labels::rate + "²)", "m/sigma_0"),
             S ? "liquid branch: S" : "liquid branch: P");
    for (std::size_t k = 0; k < f.per_mu.size(); ++k) {
      const auto& m = f.per_mu[k];
      std::vector<double> px, py, pe;
      for (const auto& p : f.points)
        if (p.mu == m.mu) {
          px.push_back(m.phi_L.value - p.phi);
          py.push_back(scaled(p, S, S ? p.S.value : p.P.value));
          pe.push_back(scaled(p, S, S ? p.S.error : p.P.error));
        }
      cv.points(fmt::format("mu={:g}", m.mu), px, py, pe, colours[k], Canvas::symbol(k));
    }
    std::vector<double> lx, ly;
    for (int i = 0; i <= 50; ++i) {
      const double t = std::log10(x.min) + (std::log10(x.max) - std::log10(x.min)) * i / 50.0;
      lx.push_back(std::pow(10.0, t)), ly.push_back(C * std::pow(lx.back(), -f.lambda.value));
    }
    cv.line("fit C y^-lambda", lx, ly, 1, 2, 1.5);
  }
  cv.write_table(caption(FigureKind::liquid_collapse));
}

}  // namespace granular::figures
