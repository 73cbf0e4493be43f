#include "analysis/hysteresis.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

namespace granular::analysis {

HysteresisResult hysteresis_area(const FlowCurve& solid, const FlowCurve& liquid, double alpha_threshold) {
  struct Row { double G, d, var; };
  std::vector<Row> rows;  // increasing G
  const double ln10 = std::log(10.0);
  for (const auto& s : solid.points) {
    for (const auto& l : liquid.points) {
      if (std::abs(s.rate - l.rate) > 1e-6 * std::abs(s.rate)) continue;
      if (!(s.S.value > 0) || !(l.S.value > 0) || !(s.rate > 0))
        return {std::nullopt, fmt::format("non-positive S or rate at rate {:g}: log10 S undefined", s.rate)};
      // d log10 S = dS / (S ln 10)
      const double es = s.S.error / (s.S.value * ln10), el = l.S.error / (l.S.value * ln10);
      rows.push_back({std::log10(s.rate), std::log10(s.S.value) - std::log10(l.S.value), es * es + el * el});
      break;
    }
  }
  if (rows.size() < 2)
    return {std::nullopt, fmt::format("the two branches share {} rate(s); the area needs at least 2", rows.size())};
  HysteresisArea a;
  a.mu = solid.mu, a.phi = solid.phi;
  a.G1 = rows.front().G, a.G2 = rows.back().G;
  a.rates = int(rows.size());
  double value = 0, var = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // trapezoid weight of row k: half the G spacing on each side
    double w = 0;
    if (k > 0) w += 0.5 * (rows[k].G - rows[k - 1].G);
    if (k + 1 < rows.size()) w += 0.5 * (rows[k + 1].G - rows[k].G);
    value += w * rows[k].d;
    var += w * w * rows[k].var;
  }
  a.alpha = {value, std::sqrt(var)};
  a.hysteretic = value > alpha_threshold;
  return {a, ""};
}

HysteresisResult hysteresis_area_over_samples(const FlowCurve& solid, const FlowCurve& liquid, double alpha_threshold) {
  std::map<std::string, std::pair<FlowCurve, FlowCurve>> sweeps;  // file -> (solid, liquid)
  for (const auto& p : solid.points) {
    auto& [s, l] = sweeps[p.file];
    s.mu = solid.mu, s.phi = solid.phi, s.branch = solid.branch;
    s.points.push_back(p);
  }
  for (const auto& p : liquid.points) {
    auto it = sweeps.find(p.file);
    if (it == sweeps.end()) continue;  // a liquid branch without its solid one
    auto& l = it->second.second;
    l.mu = liquid.mu, l.phi = liquid.phi, l.branch = liquid.branch;
    l.points.push_back(p);
  }
  std::vector<HysteresisArea> areas;
  std::string first_reason;
  for (const auto& [file, branches] : sweeps) {
    auto h = hysteresis_area(branches.first, branches.second, alpha_threshold);
    if (h.area) areas.push_back(*h.area);
    else if (first_reason.empty()) first_reason = (file.empty() ? std::string("sweep") : file) + ": " + h.reason;
  }
  if (areas.empty()) return {std::nullopt, first_reason.empty() ? "no sweep has both branches" : first_reason};
  if (areas.size() == 1) return {areas.front(), ""};
  const double n = double(areas.size());
  HysteresisArea a = areas.front();
  double mean = 0, propagated = 0;
  for (const auto& x : areas) {
    mean += x.alpha.value / n;
    propagated += x.alpha.error * x.alpha.error / (n * n);
    a.G1 = std::min(a.G1, x.G1), a.G2 = std::max(a.G2, x.G2);
    a.rates = std::max(a.rates, x.rates);
  }
  double scatter = 0;
  for (const auto& x : areas) scatter += (x.alpha.value - mean) * (x.alpha.value - mean) / (n - 1);
  a.alpha = {mean, std::sqrt(propagated + scatter / n)};
  a.samples = int(areas.size());
  a.hysteretic = mean > alpha_threshold;
  return {a, ""};
}

}  // namespace granular::analysis
