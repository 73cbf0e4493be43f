#include "periodic_images.hpp"

#include <algorithm>
#include <cmath>

namespace granular::render {

namespace {
// Squared distance from (x, y) to the box [0, L]^2 (zero inside).
double distance2_to_box(double x, double y, double L) {
  const double dx = std::max({0.0, -x, x - L});
  const double dy = std::max({0.0, -y, y - L});
  return dx * dx + dy * dy;
}
}  // namespace

std::vector<Point> boundary_images(double x, double y, double extent, double box_length,
                                   double lees_edwards_offset) {
  std::vector<Point> out;
  const double L = box_length;
  for (int b = -1; b <= 1; ++b) {
    // Crossing the top/bottom edge shifts x by +-offset; wrap back into [0, L) first so
    // that a in {-1, 0, 1} reaches every copy near the box.
    double xs = x + b * lees_edwards_offset;
    if (b != 0) xs -= L * std::floor(xs / L);
    for (int a = -1; a <= 1; ++a) {
      if (b == 0 && a == 0) continue;
      const Point p{xs + a * L, y + b * L};
      if (distance2_to_box(p.x, p.y, L) < extent * extent) out.push_back(p);
    }
  }
  return out;
}

}  // namespace granular::render
