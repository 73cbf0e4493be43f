#include "analysis/flow_curves.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <fmt/format.h>
#include <tuple>

namespace granular::analysis {

std::vector<FlowCurve> flow_curves(const std::vector<StatePoint>& points) {
  std::map<std::tuple<double, double, int>, FlowCurve> byKey;
  for (const auto& p : points) {
    if (p.method == Method::stress || p.method == Method::quasistatic) continue;
    auto& c = byKey[{p.mu, p.phi, int(p.branch)}];
    c.mu = p.mu, c.phi = p.phi, c.branch = p.branch;
    c.points.push_back(p);
  }
  std::vector<FlowCurve> out;
  for (auto& [key, c] : byKey) {
    std::sort(c.points.begin(), c.points.end(),
              [](const StatePoint& a, const StatePoint& b) { return a.rate < b.rate; });
    out.push_back(std::move(c));
  }
  return out;
}

std::optional<double> low_rate_slope(const FlowCurve& c) {
  if (c.points.size() < 2) return std::nullopt;
  const auto& a = c.points[0];
  const auto& b = c.points[1];
  if (!(a.S.value > 0) || !(b.S.value > 0) || !(a.rate > 0) || !(b.rate > a.rate)) return std::nullopt;
  return std::log(b.S.value / a.S.value) / std::log(b.rate / a.rate);
}

bool jammed_at_lowest_rate(const FlowCurve& c, double s_threshold) {
  if (c.points.empty()) return false;
  if (auto slope = low_rate_slope(c)) return *slope < 1.0;
  return c.points.front().S.value > s_threshold;
}

double isostatic_Z(double mu) { return mu > 0 ? 3.0 : 4.0; }

JammedTest jammed_state(const FlowCurve& c, double s_threshold) {
  if (c.points.empty()) return {false, "no points"};
  if (auto slope = low_rate_slope(c))
    return {*slope < 1.0, fmt::format("low-rate slope d ln S / d ln rate = {:.3g} ({} 1)", *slope, *slope < 1.0 ? "<" : ">=")};
  const auto& p = c.points.front();
  if (!(p.S.value > s_threshold)) return {false, fmt::format("one rate, S = {:.3g} <= S_th = {:g}", p.S.value, s_threshold)};
  if (!(p.Z.error > 0))
    return {false, "one rate and no coordination number without rattlers: jamming undecided (run a second rate, or set "
                   "protocol.branch = \"solid\" in its config)"};
  const double Ziso = isostatic_Z(c.mu);
  return {p.Z.value >= Ziso, fmt::format("one rate, S > S_th and Z (no rattlers) = {:.3g} {} Z_iso = {:g}", p.Z.value,
                                         p.Z.value >= Ziso ? ">=" : "<", Ziso)};
}

}  // namespace granular::analysis
