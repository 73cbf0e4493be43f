#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/hysteresis.hpp"

using namespace granular::analysis;

namespace {
// Rates gamma_0 a^-k, k = 0..N_s, a = 10^0.1, gamma_0 = 5e-4 (docs/MODEL.md 4.4).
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

// Branches that cross in the middle of the G range, log10 S_- - log10 S_+ = 0.3 (G - G_mid):
// the signed areas cancel, alpha = 0 (an |S_+ - S_-| or a missing half would not give 0).
TEST(Hysteresis, CrossingBranchesCancelToZeroArea) {
  auto s = branch(Branch::solid, 0.01, nullptr);
  auto l = s;
  l.branch = Branch::liquid;
  const double Gmid = 0.5 * (std::log10(s.points.front().rate) + std::log10(s.points.back().rate));
  for (auto& p : l.points) p.S.value *= std::pow(10.0, 0.3 * (std::log10(p.rate) - Gmid));
  auto h = hysteresis_area(s, l);
  ASSERT_TRUE(h.area);
  EXPECT_NEAR(h.area->alpha.value, 0.0, 1e-9);
  EXPECT_FALSE(h.area->hysteretic);
}

// The liquid branch above the solid one, S_- = 2 S_+: alpha = -log10(2) (G_2 - G_1) < 0, so
// the sign follows the definition (S_+ from the decreasing process) and is not hysteretic.
TEST(Hysteresis, LiquidAboveSolidGivesANegativeArea) {
  auto s = branch(Branch::solid, 0.01, nullptr);
  auto l = s;
  l.branch = Branch::liquid;
  for (auto& p : l.points) p.S.value *= 2.0;
  auto h = hysteresis_area(s, l);
  ASSERT_TRUE(h.area);
  EXPECT_NEAR(h.area->alpha.value, -std::log10(2.0) * 2.0, 1e-9);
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

namespace {
FlowCurve from_file(FlowCurve c, const std::string& file) {
  for (auto& p : c.points) p.file = file;
  return c;
}
FlowCurve merged(const FlowCurve& a, const FlowCurve& b) {
  FlowCurve c = a;
  c.points.insert(c.points.end(), b.points.begin(), b.points.end());
  return c;
}
}  // namespace

// Two sweeps at one (mu, phi): one loops (alpha = 4, as above), the other does not (both
// branches jammed). Each sweep's area, then the mean 2, with the seed-to-seed scatter in
// its error: s = 2 sqrt(2), s / sqrt(2) = 2.
TEST(Hysteresis, SamplesAreAveragedSweepBySweep) {
  const FlowCurve loop_s = from_file(branch(Branch::solid, 0.01, nullptr), "a.h5");
  const FlowCurve loop_l = from_file(branch(Branch::liquid, 0.01, nullptr), "a.h5");
  const FlowCurve flat_s = from_file(branch(Branch::solid, 0.01, nullptr), "b.h5");
  const FlowCurve flat_l = from_file(branch(Branch::solid, 0.01, nullptr), "b.h5");
  auto h = hysteresis_area_over_samples(merged(loop_s, flat_s), merged(loop_l, flat_l));
  ASSERT_TRUE(h.area) << h.reason;
  EXPECT_EQ(h.area->samples, 2);
  EXPECT_NEAR(h.area->alpha.value, 2.0, 1e-9);
  EXPECT_NEAR(h.area->alpha.error, 2.0, 0.01);
  EXPECT_TRUE(h.area->hysteretic);
  EXPECT_EQ(h.area->rates, 21);
  // One sweep: the same as hysteresis_area.
  auto one = hysteresis_area_over_samples(loop_s, loop_l);
  auto ref = hysteresis_area(loop_s, loop_l);
  ASSERT_TRUE(one.area && ref.area);
  EXPECT_EQ(one.area->alpha.value, ref.area->alpha.value);
  EXPECT_EQ(one.area->alpha.error, ref.area->alpha.error);
  EXPECT_EQ(one.area->samples, 1);
}

// A solid branch whose sweep has no liquid branch is not paired with another sweep's.
TEST(Hysteresis, BranchesArePairedWithinOneSweepOnly) {
  const FlowCurve s = from_file(branch(Branch::solid, 0.01, nullptr), "a.h5");
  const FlowCurve l = from_file(branch(Branch::liquid, 0.01, nullptr), "b.h5");
  auto h = hysteresis_area_over_samples(s, l);
  EXPECT_FALSE(h.area);
  EXPECT_NE(h.reason.find("a.h5"), std::string::npos) << h.reason;
}
