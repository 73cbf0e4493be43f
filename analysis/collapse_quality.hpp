// How well curves collapse onto one master curve: the Houdayer-Hartmann measure
// (J. Houdayer and A. K. Hartmann, Phys. Rev. B 70, 014418 (2004)).
// For every point i of curve p the master curve is estimated from the other curves alone:
// a weighted straight line through, from each other curve, the two points bracketing x_i,
// giving Y_i +- dY_i. Then
//   Q = (1 / N_over) sum_i (y_i - Y_i)^2 / (dy_i^2 + dY_i^2),
// summed over the N_over points that overlap another curve. Q ~ 1 for a collapse within the
// errors; Q >> 1 means the curves do not collapse.
#pragma once
#include <optional>
#include <vector>

namespace granular::analysis {

struct CollapsePoint {
  double x = 0, y = 0, dy = 0;
  int curve = 0;  // which curve (e.g. the index of mu)
};

struct CollapseQuality {
  double value = 0;
  int overlapping_points = 0;
};

// In log-log coordinates (ln x, ln y, dy / y), where power laws are straight: points with
// x <= 0, y <= 0 or dy <= 0 are left out. Empty when no point overlaps another curve (e.g. a
// single curve).
std::optional<CollapseQuality> houdayer_hartmann(const std::vector<CollapsePoint>& points);

}  // namespace granular::analysis
