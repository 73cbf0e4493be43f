#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/hysteresis.hpp"

using namespace granular::analysis;

namespace {
// Rates gamma_0 a^-k, k = 0..N_s, a = 10^0.1, gamma_0 = 5e-4 (MODEL.md 4.4).
FlowCurve branch(Branch b, double rel_err, std::mt19937_64* rng) {
  FlowCurve c;
  c.mu = 2.0, c.phi = 0.79, c.branch = b;
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 20; k >= 0; --k) {
    StatePoint p;
    p.rate = 5e-4 * std::pow(10.0, -0.1 * k);
    // solid branch: yield stress 1e-3; liquid branch: Bagnold, S = 1e-3 (rate / 5e-4)^2
    double S = b == Branch::solid ? 1e-3 : 1e-3 * std::pow(p.rate / 5e-4, 2);
    if (rng) S *= 1 + rel_err * g(*rng);
    p.S = {S, rel_err * S};
    p.P = {1.0, 0.01};
    c.points.push_back(p);
  }
  return c;
}
}  // namespace

// log10 S_+ - log10 S_- = -2 (G - G_2): alpha = int_{G_1}^{G_2} -2 (G - G_2) dG = (G_2 - G_1)^2 = 4.
TEST(Hysteresis, AreaOfAPlantedLoopIsAnalytic) {
  auto h = hysteresis_area(branch(Branch::solid, 0.01, nullptr), branch(Branch::liquid, 0.01, nullptr));
  ASSERT_TRUE(h.area) << h.reason;
  EXPECT_NEAR(h.area->alpha.value, 4.0, 1e-9);
  EXPECT_NEAR(h.area->G2 - h.area->G1, 2.0, 1e-9);
  EXPECT_EQ(h.area->rates, 21);
  EXPECT_TRUE(h.area->hysteretic);
}

TEST(Hysteresis, NoLoopMeansZeroArea) {
  auto s = branch(Branch::solid, 0.01, nullptr);
  auto l = s;
  l.branch = Branch::liquid;
  auto h = hysteresis_area(s, l);
  ASSERT_TRUE(h.area);
  EXPECT_NEAR(h.area->alpha.value, 0.0, 1e-12);
  EXPECT_FALSE(h.area->hysteretic);
}

TEST(Hysteresis, PropagatedErrorMatchesTheScatterOverNoiseDraws) {
  std::mt19937_64 rng(7);
  std::vector<double> a;
  double reported = 0;
  for (int k = 0; k < 400; ++k) {
    auto h = hysteresis_area(branch(Branch::solid, 0.05, &rng), branch(Branch::liquid, 0.05, &rng));
    a.push_back(h.area->alpha.value);
    reported = h.area->alpha.error;
  }
  double m = 0, v = 0;
  for (double x : a) m += x / a.size();
  for (double x : a) v += (x - m) * (x - m) / (a.size() - 1);
  EXPECT_NEAR(std::sqrt(v), reported, 0.15 * reported);
  EXPECT_NEAR(m, 4.0, 4 * reported / std::sqrt(400.0));
}

TEST(Hysteresis, TooFewCommonRatesIsRefusedWithAReason) {
  auto s = branch(Branch::solid, 0.01, nullptr);
  auto l = branch(Branch::liquid, 0.01, nullptr);
  l.points.resize(1);
  auto h = hysteresis_area(s, l);
  EXPECT_FALSE(h.area);
  EXPECT_NE(h.reason.find("at least 2"), std::string::npos);
}
