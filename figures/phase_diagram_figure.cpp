// The phase diagram in the paper's form (its Fig. 9): the hysteresis area alpha(mu, phi) as a
// grey scale (white 0, black the largest alpha) over the state points that were measured, the
// region alpha > alpha_th enclosed by PLplot's contour of that grid, and phi_C(mu), phi_S(mu),
// phi_L(mu) with their error bars (docs/MODEL.md section 6).
#include <algorithm>
#include <map>

#include "figures/figures.hpp"
#include "figures/labels.hpp"

namespace granular::figures {

namespace {
// Cell edges around sorted values: midpoints, and half a spacing beyond the ends, so that
// every value sits in the middle of its cell.
std::vector<double> edges(const std::vector<double>& v, double lone_half) {
  std::vector<double> e(v.size() + 1);
  if (v.size() == 1) return {v[0] - lone_half, v[0] + lone_half};
  e.front() = v.front() - (v[1] - v[0]) / 2;
  for (std::size_t i = 1; i < v.size(); ++i) e[i] = (v[i - 1] + v[i]) / 2;
  e.back() = v.back() + (v.back() - v[v.size() - 2]) / 2;
  return e;
}

// alpha of one mu column at phi: linear between its measured phi, its end value beyond them
// (the contour then never crosses a column outside the phi it measured).
double column_value(const std::vector<std::pair<double, double>>& col, double phi) {
  if (phi <= col.front().first) return col.front().second;
  if (phi >= col.back().first) return col.back().second;
  const auto it = std::lower_bound(col.begin(), col.end(), phi, [](const auto& p, double x) { return p.first < x; });
  const auto& [p1, a1] = *it;
  const auto& [p0, a0] = *(it - 1);
  return a0 + (a1 - a0) * (phi - p0) / (p1 - p0);
}
}  // namespace

PhaseGrid phase_grid(const std::vector<analysis::HysteresisArea>& areas) {
  PhaseGrid g;
  std::map<double, std::vector<std::pair<double, double>>> columns;
  for (const auto& h : areas) columns[h.mu].push_back({h.phi, h.alpha.value}), g.phi.push_back(h.phi);
  g.phi = labels::distinct(g.phi);
  for (auto& [mu, col] : columns) {
    std::sort(col.begin(), col.end());
    g.mu.push_back(mu);
    std::vector<double> z;
    for (double p : g.phi) z.push_back(column_value(col, p));
    g.alpha.push_back(std::move(z));
  }
  return g;
}

void draw_phase_diagram(const FitReport& r, const std::string& path, FigureSize size) {
  std::vector<double> mus, phis;
  for (const auto& row : r.per_mu)
    for (const auto* e : {&row.phi_C, &row.phi_S, &row.phi_L})
      if (*e) mus.push_back(row.mu), phis.push_back((*e)->value);
  if (mus.empty() && r.hysteresis.empty()) throw NoFigureData("no phi_C, phi_S, phi_L or hysteresis area in the report");
  // Each measured (mu, phi) owns the cell between the midpoints to its neighbours: in mu among
  // the mu measured, in phi among the phi measured at that mu.
  std::vector<double> hmu;
  for (const auto& h : r.hysteresis) hmu.push_back(h.mu);
  hmu = labels::distinct(hmu);
  // A cell is at most 6 % of the mu range wide on either side, so that sparse mu stay cells.
  auto em = edges(hmu.empty() ? std::vector<double>{0.0} : hmu, 0.05);
  std::vector<double> m_lo(hmu.size()), m_hi(hmu.size());
  {
    std::vector<double> all = hmu;
    for (const auto& row : r.per_mu) all.push_back(row.mu);
    const auto [lo, hi] = std::minmax_element(all.begin(), all.end());
    const double cap = hmu.empty() ? 0.05 : std::max(0.06 * (*hi - *lo), 1e-3);
    for (std::size_t i = 0; i < hmu.size(); ++i)
      m_lo[i] = std::max(em[i], hmu[i] - cap), m_hi[i] = std::min(em[i + 1], hmu[i] + cap);
  }
  struct Cell {
    double x0, x1, y0, y1;
    const analysis::HysteresisArea* h;
  };
  std::vector<Cell> cells;
  double alpha_max = 0;
  for (std::size_t i = 0; i < hmu.size(); ++i) {
    std::vector<const analysis::HysteresisArea*> col;
    for (const auto& h : r.hysteresis)
      if (h.mu == hmu[i]) col.push_back(&h);
    std::sort(col.begin(), col.end(), [](auto* a, auto* b) { return a->phi < b->phi; });
    std::vector<double> cp;
    for (auto* h : col) cp.push_back(h->phi);
    const auto ep = edges(cp, 0.002);
    for (std::size_t j = 0; j < col.size(); ++j) {
      cells.push_back({m_lo[i], m_hi[i], ep[j], ep[j + 1], col[j]});
      alpha_max = std::max(alpha_max, col[j]->alpha.value);
      mus.push_back(m_lo[i]), mus.push_back(m_hi[i]), phis.push_back(ep[j]), phis.push_back(ep[j + 1]);
    }
  }
  const Axis x = linear_axis(mus, "friction coefficient " + labels::mu, units::none, 0.02);
  const Axis y = linear_axis(phis, "area fraction " + labels::phi, units::none, 0.03);
  const double th = r.options.alpha_threshold;
  struct Series {
    const char* name;
    const char* label;
    std::optional<analysis::Estimate> analysis::PerMuRow::*field;
    int colour, symbol;
  };
  const Series series[] = {{"phi_C", "φ_C", &analysis::PerMuRow::phi_C, 2, 0},
                           {"phi_S", "φ_S", &analysis::PerMuRow::phi_S, 3, 1},
                           {"phi_L", "φ_L", &analysis::PerMuRow::phi_L, 4, 2}};
  std::vector<LegendEntry> legend;
  for (const auto& s : series)
    for (const auto& row : r.per_mu)
      if (row.*(s.field)) {
        legend.push_back({s.label, s.colour, s.symbol, 1});
        break;
      }
  const PhaseGrid grid = phase_grid(r.hysteresis);
  const bool contour = grid.mu.size() >= 2 && grid.phi.size() >= 2;
  if (contour) legend.push_back({fmt::format("{} = {:g}", labels::alpha, th), 1, -1, 1});
  const GreyScale grey{labels::alpha, alpha_max > 0 ? alpha_max : 1.0};
  const auto lines = contour ? contour_lines(grid.mu, grid.phi, grid.alpha, th) : std::vector<Polyline>{};
  Canvas cv(path, size);
  cv.key(legend, nullptr, cells.empty() ? nullptr : &grey);
  cv.panel(x, y);
  for (const auto& c : cells)
    cv.grey_cell("alpha", c.x0, c.x1, c.y0, c.y1, c.h->mu, c.h->phi, c.h->alpha.value, c.h->alpha.error, grey.max);
  if (!cells.empty()) cv.redraw_box();
  cv.contour("alpha_th", lines, th, 1);
  for (const auto& s : series) {
    std::vector<double> px, py, pe;
    for (const auto& row : r.per_mu)
      if (const auto& e = row.*(s.field)) px.push_back(row.mu), py.push_back(e->value), pe.push_back(e->error);
    if (px.empty()) continue;
    cv.line(s.name, px, py, s.colour, 1, 1.5);
    cv.points(s.name, px, py, pe, s.colour, s.symbol);
  }
  cv.write_table(caption(FigureKind::phase_diagram));
}

}  // namespace granular::figures
