#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/collapse_quality.hpp"

using namespace granular::analysis;

namespace {
// Three curves y = 2 x (1 + noise) on interleaved x grids, optionally shifted in x.
std::vector<CollapsePoint> curves(double shift, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<CollapsePoint> pts;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 12; ++k) {
      const double x = 0.001 * std::pow(1.5, k + c / 3.0);
      const double y = 2 * x * std::exp(0.02 * g(rng));
      pts.push_back({x * (c == 1 ? 1 + shift : 1.0), y, 0.02 * y, c});
    }
  return pts;
}
}  // namespace

TEST(CollapseQuality, NearOneForACollapseWithinTheErrors) {
  std::mt19937_64 rng(21);
  double mean = 0;
  for (int k = 0; k < 20; ++k) mean += houdayer_hartmann(curves(0.0, rng))->value / 20;
  EXPECT_GT(mean, 0.6);
  EXPECT_LT(mean, 1.6);
}

TEST(CollapseQuality, LargeWhenOneCurveIsOffTheMasterCurve) {
  std::mt19937_64 rng(22);
  auto q = houdayer_hartmann(curves(0.3, rng));  // 30 % off in x: ~ 26 % off in y, 13 errors
  ASSERT_TRUE(q);
  EXPECT_GT(q->value, 20.0);
}

TEST(CollapseQuality, UndefinedForASingleCurve) {
  std::mt19937_64 rng(23);
  auto pts = curves(0.0, rng);
  std::erase_if(pts, [](const CollapsePoint& p) { return p.curve != 0; });
  EXPECT_FALSE(houdayer_hartmann(pts));
}
