#include "analysis/collapse_quality.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace granular::analysis {

std::optional<CollapseQuality> houdayer_hartmann(const std::vector<CollapsePoint>& points) {
  struct P { double X, Y, dY; };
  std::map<int, std::vector<P>> curves;
  for (const auto& p : points)
    if (p.x > 0 && p.y > 0 && p.dy > 0) curves[p.curve].push_back({std::log(p.x), std::log(p.y), p.dy / p.y});
  for (auto& [c, v] : curves) std::sort(v.begin(), v.end(), [](const P& a, const P& b) { return a.X < b.X; });

  double sum = 0;
  int used = 0;
  for (const auto& [c, mine] : curves) {
    for (const auto& pt : mine) {
      // Neighbours: from each other curve the pair that brackets pt.X.
      double K = 0, Kx = 0, Kxx = 0, Ky = 0, Kxy = 0;
      int n = 0;
      for (const auto& [c2, other] : curves) {
        if (c2 == c) continue;
        auto hi = std::lower_bound(other.begin(), other.end(), pt.X, [](const P& a, double x) { return a.X < x; });
        if (hi == other.begin() || hi == other.end()) continue;
        for (auto q : {*(hi - 1), *hi}) {
          const double w = 1.0 / (q.dY * q.dY);
          K += w, Kx += w * q.X, Kxx += w * q.X * q.X, Ky += w * q.Y, Kxy += w * q.X * q.Y;
          ++n;
        }
      }
      if (n < 2) continue;
      const double D = K * Kxx - Kx * Kx;
      if (!(D > 0)) continue;
      const double Y = ((Kxx * Ky - Kx * Kxy) + pt.X * (K * Kxy - Kx * Ky)) / D;
      const double dY2 = (Kxx - 2 * pt.X * Kx + pt.X * pt.X * K) / D;
      sum += (pt.Y - Y) * (pt.Y - Y) / (pt.dY * pt.dY + dY2);
      ++used;
    }
  }
  if (used == 0) return std::nullopt;
  return CollapseQuality{sum / used, used};
}

}  // namespace granular::analysis
