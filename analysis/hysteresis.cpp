#include "analysis/hysteresis.hpp"

#include <cmath>
#include <fmt/format.h>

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

}  // namespace granular::analysis
