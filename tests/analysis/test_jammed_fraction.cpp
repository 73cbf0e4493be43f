#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/jammed_fraction.hpp"

using namespace granular::analysis;

namespace {
// QS samples around a planted step f = Phi((phi - phi_C) / w): a jammed sample carries a
// yield stress well above S_th, an unjammed one a stress well below it.
std::vector<QsSample> samples(double mu, double phi_C, double w, int per_phi, std::mt19937_64& rng,
                              double spacing = 0.002, int phis = 11, double offset = 0.0) {
  std::vector<QsSample> out;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < phis; ++k) {
    const double phi = phi_C + offset + spacing * (k - phis / 2);
    const double F = 0.5 * (1 + std::erf((phi - phi_C) / (w * M_SQRT2)));
    for (int s = 0; s < per_phi; ++s) {
      QsSample q;
      q.mu = mu, q.phi = phi, q.sample = s;
      q.S = {u(rng) < F ? 3e-5 : 2e-9, 1e-10};
      out.push_back(q);
    }
  }
  return out;
}
}  // namespace

TEST(JammedFraction, CountsSamplesAboveTheThreshold) {
  std::vector<QsSample> s(4);
  for (int i = 0; i < 4; ++i) s[i].phi = 0.8, s[i].S = {i < 3 ? 2e-7 : 5e-8, 0};
  auto f = jammed_fraction(s, 1e-7);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].samples, 4);
  EXPECT_EQ(f[0].jammed, 3);
  EXPECT_EQ(jammed_fraction(s, 3e-7)[0].jammed, 0);  // the threshold is configurable
}

TEST(JammedFraction, RecoversThePlantedPhiCWithinThreeErrors) {
  std::mt19937_64 rng(11);
  JammedFractionOptions o;
  o.bootstrap = 100;
  auto fits = fit_jammed_fractions(samples(2.0, 0.795, 0.004, 40, rng), o);
  ASSERT_EQ(fits.size(), 1u);
  const auto& f = fits[0];
  ASSERT_TRUE(f.phi_C) << (f.not_fitted.empty() ? "" : f.not_fitted[0].reason);
  EXPECT_EQ(f.method, "erf fit");
  EXPECT_LT(std::abs(f.phi_C->value - 0.795), 3 * f.phi_C->error);
  EXPECT_LT(std::abs(f.width->value - 0.004), 3 * f.width->error);
  EXPECT_LT(f.phi_C->error, 0.002);
  ASSERT_TRUE(f.phi_C->bootstrap_error);  // the bootstrap over samples agrees with the covariance
  EXPECT_NEAR(*f.phi_C->bootstrap_error / f.phi_C->error, 1.0, 0.35);
  EXPECT_LT(f.quality.reduced_chi2(), 3.0);
}

TEST(JammedFraction, ErrorsAreHonestOverRepeatedNoiseDraws) {
  std::mt19937_64 rng(12);
  JammedFractionOptions o;
  o.bootstrap = 0;
  const int draws = 200;
  int covered = 0, fitted = 0;
  for (int k = 0; k < draws; ++k) {
    auto f = fit_jammed_fractions(samples(0.0, 0.843, 0.004, 30, rng), o)[0];
    if (!f.phi_C || f.method != "erf fit") continue;
    ++fitted;
    covered += std::abs(f.phi_C->value - 0.843) < f.phi_C->error ? 1 : 0;
  }
  ASSERT_GT(fitted, draws * 9 / 10);
  const double rate = double(covered) / fitted;
  EXPECT_GT(rate, 0.58);  // nominal 0.683
  EXPECT_LT(rate, 0.78);
}

TEST(JammedFraction, AllBelowThresholdGivesAReasonNotANumber) {
  std::mt19937_64 rng(13);
  auto s = samples(0.2, 0.9, 0.004, 10, rng, 0.002, 11, -0.1);  // every phi far below phi_C
  auto f = fit_jammed_fractions(s)[0];
  EXPECT_FALSE(f.phi_C);
  ASSERT_FALSE(f.not_fitted.empty());
  EXPECT_NE(f.not_fitted[0].reason.find("all below threshold"), std::string::npos);
}

TEST(JammedFraction, TooFewAreaFractionsGivesAReason) {
  std::mt19937_64 rng(14);
  auto f = fit_jammed_fractions(samples(0.2, 0.825, 0.004, 10, rng, 0.002, 2))[0];
  EXPECT_FALSE(f.phi_C);
  ASSERT_FALSE(f.not_fitted.empty());
  EXPECT_NE(f.not_fitted[0].reason.find("at least 3"), std::string::npos);
}

TEST(JammedFraction, AStepSharperThanThePhiSpacingIsBracketed) {
  std::mt19937_64 rng(15);
  auto f = fit_jammed_fractions(samples(2.0, 0.796, 1e-6, 10, rng, 0.002, 7, 0.001))[0];
  ASSERT_TRUE(f.phi_C);
  EXPECT_EQ(f.method, "bracket");
  EXPECT_NEAR(f.phi_C->value, 0.796, 1e-9);  // middle of the gap (0.795, 0.797)
  EXPECT_NEAR(f.phi_C->error, 0.002 / std::sqrt(12.0), 1e-12);
  EXPECT_FALSE(f.width);
}
