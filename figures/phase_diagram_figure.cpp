// The phase diagram (paper Fig. 8): phi_C(mu), phi_S(mu), phi_L(mu) with error bars against
// mu, over the hysteresis area alpha(mu, phi) as a grey map (white 0, black the largest alpha)
// with the alpha = alpha_th contour. Each measured (mu, phi) owns the cell between the
// midpoints to its neighbours (in mu, not beyond the
// outermost mu measured); grid points without a sweep count as alpha = 0 for the contour.
#include <algorithm>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

namespace {
// Cell edges around sorted values: midpoints, and half a spacing beyond the ends.
std::vector<double> edges(const std::vector<double>& v) {
  std::vector<double> e(v.size() + 1);
  const double half = v.size() > 1 ? (v[1] - v[0]) / 2 : 0.05 * std::max(1.0, std::abs(v[0]));
  e.front() = v.front() - half;
  for (std::size_t i = 1; i < v.size(); ++i) e[i] = (v[i - 1] + v[i]) / 2;
  e.back() = v.back() + (v.size() > 1 ? (v.back() - v[v.size() - 2]) / 2 : half);
  return e;
}
}  // namespace

void draw_phase_diagram(const FitReport& r, const std::string& path, FigureSize size) {
  std::vector<double> mus, phis;
  for (const auto& row : r.per_mu)
    for (const auto* e : {&row.phi_C, &row.phi_S, &row.phi_L})
      if (*e) mus.push_back(row.mu), phis.push_back((*e)->value);
  for (const auto& h : r.hysteresis) mus.push_back(h.mu), phis.push_back(h.phi);
  if (mus.empty()) throw NoFigureData("no phi_C, phi_S, phi_L or hysteresis area in the report");
  const std::vector<double> hmu = [&] {
    std::vector<double> v;
    for (const auto& h : r.hysteresis) v.push_back(h.mu);
    return labels::distinct(v);
  }();
  const std::vector<double> hphi = [&] {
    std::vector<double> v;
    for (const auto& h : r.hysteresis) v.push_back(h.phi);
    return labels::distinct(v);
  }();
  std::vector<double> xr = mus, yr = phis;
  if (!hmu.empty()) {
    const auto ep = edges(hphi);
    yr.push_back(ep.front()), yr.push_back(ep.back());
  }
  Axis x = linear_axis(xr, "friction coefficient " + labels::mu, 0.03);
  Axis y = linear_axis(yr, "area fraction " + labels::phi, 0.03);
  Canvas cv(path, size);
  cv.panel(x, y, "phase diagram");
  std::vector<LegendEntry> legend;
  if (!r.hysteresis.empty()) {
    double alpha_max = 0;
    for (const auto& h : r.hysteresis) alpha_max = std::max(alpha_max, h.alpha.value);
    // The mu cells stop at the outermost measured mu: no map is drawn beyond the data.
    auto em = edges(hmu);
    em.front() = hmu.front(), em.back() = hmu.back();
    const auto ep = edges(hphi);
    std::vector<std::vector<double>> grid(hmu.size(), std::vector<double>(hphi.size(), 0.0));
    for (const auto& h : r.hysteresis) {
      const std::size_t i = labels::index_of(hmu, h.mu), j = labels::index_of(hphi, h.phi);
      grid[i][j] = h.alpha.value;
      cv.grey_cell(em[i], em[i + 1], ep[j], ep[j + 1], alpha_max > 0 ? std::max(0.0, h.alpha.value) / alpha_max : 0);
    }
    cv.redraw_box();
    const double th = r.options.alpha_threshold;
    cv.contour(hmu, hphi, grid, th, 3);
    legend.push_back({fmt::format("{} (grey: 0 to {:.2g})", labels::alpha, alpha_max), 10, 1, 0});
    legend.push_back({fmt::format("{} = {:g}", labels::alpha, th), 3, -1, 1});
  }
  struct Series {
    const char* name;
    std::optional<analysis::Estimate> analysis::PerMuRow::*field;
    int colour, symbol;
  };
  const Series series[] = {{"φ_C", &analysis::PerMuRow::phi_C, 2, 0},
                           {"φ_S", &analysis::PerMuRow::phi_S, 4, 1},
                           {"φ_L", &analysis::PerMuRow::phi_L, 6, 2}};
  for (const auto& s : series) {
    std::vector<double> px, py, pe;
    for (const auto& row : r.per_mu)
      if (const auto& e = row.*(s.field)) px.push_back(row.mu), py.push_back(e->value), pe.push_back(e->error);
    if (px.empty()) continue;
    cv.line(px, py, s.colour, 1, 1.5);
    cv.points(px, py, pe, s.colour, s.symbol);
    legend.push_back({s.name, s.colour, s.symbol, 1});
  }
  cv.legend(legend, true, true);
}

}  // namespace granular::figures
