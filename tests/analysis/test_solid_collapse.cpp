#include <gtest/gtest.h>

#include "analysis/solid_collapse.hpp"
#include "synthetic.hpp"

using namespace granular::analysis;
using granular::analysis::synth::pull;

namespace {
SolidCollapseOptions options(int bootstrap) {
  SolidCollapseOptions o;
  o.bootstrap = bootstrap;
  return o;
}
}  // namespace

TEST(SolidCollapse, RecoversEveryPlantedParameterWithinThreeErrors) {
  synth::SolidTruth t;
  std::mt19937_64 rng(31);
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), options(100));
  ASSERT_FALSE(fit.failure) << *fit.failure;
  ASSERT_EQ(fit.per_mu.size(), t.mu.size());
  for (std::size_t m = 0; m < t.mu.size(); ++m) {
    const auto& pm = fit.per_mu[m];
    EXPECT_EQ(pm.mu, t.mu[m]);
    EXPECT_LT(pull(pm.phi_S, t.phi_S[m]), 3.0) << "phi_S at mu " << t.mu[m];
    ASSERT_TRUE(pm.Z_c);
    EXPECT_LT(pull(*pm.Z_c, t.Z_c[m]), 3.0) << "Z_c at mu " << t.mu[m];
    if (m == 0) {
      EXPECT_FALSE(pm.A);  // the normalisation A(smallest mu) = 1
    } else {
      ASSERT_TRUE(pm.A);
      EXPECT_LT(pull(*pm.A, t.A[m]), 3.0) << "A at mu " << t.mu[m];
    }
  }
  EXPECT_LT(pull(fit.beta, t.beta), 3.0);
  ASSERT_TRUE(fit.zeta);
  EXPECT_LT(pull(*fit.zeta, t.zeta), 3.0);
  EXPECT_LT(pull(fit.c_S, t.c_S), 3.0);
  EXPECT_LT(pull(fit.c_P, t.c_P), 3.0);
  // The errors are small enough to mean something, and the bootstrap agrees with them.
  EXPECT_LT(fit.per_mu[1].phi_S.error, 1e-3);
  ASSERT_TRUE(fit.beta.bootstrap_error);
  EXPECT_NEAR(*fit.beta.bootstrap_error / fit.beta.error, 1.0, 0.3);
  EXPECT_GT(fit.quality.reduced_chi2(), 0.5);
  EXPECT_LT(fit.quality.reduced_chi2(), 1.6);
  ASSERT_TRUE(fit.collapse_S && fit.collapse_P && fit.collapse_Z);
  EXPECT_LT(fit.collapse_S->value, 3.0);
  EXPECT_LT(fit.collapse_P->value, 3.0);
}

TEST(SolidCollapse, FixedExponentsAreHeldAndTheRestStillRecovered) {
  synth::SolidTruth t;
  std::mt19937_64 rng(32);
  auto o = options(0);
  o.fixed_beta = 1.0, o.fixed_zeta = 0.5;
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), o);
  ASSERT_FALSE(fit.failure) << *fit.failure;
  EXPECT_TRUE(fit.beta.fixed);
  EXPECT_EQ(fit.beta.value, 1.0);
  EXPECT_TRUE(fit.zeta->fixed);
  for (std::size_t m = 0; m < t.mu.size(); ++m) EXPECT_LT(pull(fit.per_mu[m].phi_S, t.phi_S[m]), 3.0);
  // Fixing two exponents at their true values shrinks the phi_S errors.
  auto free = fit_solid_collapse(synth::solid_data(t, rng), options(0));
  EXPECT_LT(fit.per_mu[2].phi_S.error, free.per_mu[2].phi_S.error);
}

TEST(SolidCollapse, WrongExponentIsVisibleInChiSquare) {
  synth::SolidTruth t;
  t.beta = 1.3;  // data with beta = 1.3 forced through beta = 1
  std::mt19937_64 rng(33);
  auto o = options(0);
  o.fixed_beta = 1.0;
  o.loss = Loss::none;
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), o);
  ASSERT_FALSE(fit.failure);
  EXPECT_GT(fit.quality.reduced_chi2(), 5.0);
}

TEST(SolidCollapse, ErrorsAreHonestOverRepeatedNoiseDraws) {
  synth::SolidTruth t;
  std::mt19937_64 rng(34);
  const int draws = 150;
  int c_phi = 0, c_A = 0, c_beta = 0, c_Zc = 0, c_zeta = 0, n = 0;
  for (int k = 0; k < draws; ++k) {
    auto fit = fit_solid_collapse(synth::solid_data(t, rng), options(0));
    if (fit.failure) continue;
    ++n;
    c_phi += pull(fit.per_mu[1].phi_S, t.phi_S[1]) < 1;
    c_A += pull(*fit.per_mu[2].A, t.A[2]) < 1;
    c_beta += pull(fit.beta, t.beta) < 1;
    c_Zc += pull(*fit.per_mu[3].Z_c, t.Z_c[3]) < 1;
    c_zeta += pull(*fit.zeta, t.zeta) < 1;
  }
  ASSERT_EQ(n, draws);
  for (int c : {c_phi, c_A, c_beta, c_Zc, c_zeta}) {
    const double rate = double(c) / n;  // nominal 0.683; +- 3 binomial sd over 150 draws
    EXPECT_GT(rate, 0.56);
    EXPECT_LT(rate, 0.81);
  }
}

TEST(SolidCollapse, PhiS0CanBeTiedToPhiC0) {
  synth::SolidTruth t;
  std::mt19937_64 rng(35);
  auto o = options(0);
  o.phi_S0 = Estimate(0.8431, 0.0004);
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), o);
  ASSERT_FALSE(fit.failure);
  EXPECT_TRUE(fit.per_mu[0].phi_S.fixed);
  EXPECT_EQ(fit.per_mu[0].phi_S.value, 0.8431);
  EXPECT_EQ(fit.per_mu[0].phi_S.error, 0.0004);
  EXPECT_LT(pull(fit.per_mu[1].phi_S, t.phi_S[1]), 3.0);
}

TEST(SolidCollapse, OneMuFitsPhiSButRefusesAAndTheCollapseQuality) {
  synth::SolidTruth t;
  t.mu = {2.0}, t.phi_S = {0.79}, t.A = {0.3}, t.Z_c = {3.1};
  std::mt19937_64 rng(36);
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), options(0));
  ASSERT_FALSE(fit.failure);
  EXPECT_LT(pull(fit.per_mu[0].phi_S, 0.79), 3.0);
  EXPECT_FALSE(fit.collapse_S);
  bool a = false, q = false;
  for (const auto& n : fit.not_fitted) {
    a |= n.quantity == "A" && n.reason.find("only one mu") != std::string::npos;
    q |= n.quantity == "collapse_quality" && n.reason.find("only one mu") != std::string::npos;
  }
  EXPECT_TRUE(a);
  EXPECT_TRUE(q);
}

TEST(SolidCollapse, TooFewPointsIsAMessageNotANumber) {
  synth::SolidTruth t;
  t.x = {0.004, 0.01};
  std::mt19937_64 rng(37);
  auto fit = fit_solid_collapse(synth::solid_data(t, rng), options(0));
  ASSERT_TRUE(fit.failure);
  EXPECT_NE(fit.failure->find("at least 3"), std::string::npos);
  EXPECT_TRUE(fit.per_mu.empty());
}
