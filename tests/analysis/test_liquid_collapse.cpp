#include <gtest/gtest.h>

#include "analysis/liquid_collapse.hpp"
#include "synthetic.hpp"

using namespace granular::analysis;
using granular::analysis::synth::pull;

TEST(LiquidCollapse, RecoversEveryPlantedParameterWithinThreeErrors) {
  synth::LiquidTruth t;
  std::mt19937_64 rng(41);
  LiquidCollapseOptions o;
  o.bootstrap = 100;
  auto fit = fit_liquid_collapse(synth::liquid_data(t, rng), o);
  ASSERT_FALSE(fit.failure) << *fit.failure;
  ASSERT_EQ(fit.per_mu.size(), t.mu.size());
  for (std::size_t m = 0; m < t.mu.size(); ++m) {
    const auto& pm = fit.per_mu[m];
    EXPECT_LT(pull(pm.phi_L, t.phi_L[m]), 3.0) << "phi_L at mu " << t.mu[m];
    if (m == 0) continue;
    EXPECT_LT(pull(*pm.B_S, t.B_S[m]), 3.0) << "B_S at mu " << t.mu[m];
    EXPECT_LT(pull(*pm.B_P, t.B_P[m]), 3.0) << "B_P at mu " << t.mu[m];
  }
  EXPECT_LT(pull(fit.lambda, t.lambda), 3.0);
  EXPECT_LT(fit.lambda.error, 0.5);
  ASSERT_TRUE(fit.lambda.bootstrap_error);
  EXPECT_NEAR(*fit.lambda.bootstrap_error / fit.lambda.error, 1.0, 0.3);
  EXPECT_GT(fit.quality.reduced_chi2(), 0.5);
  EXPECT_LT(fit.quality.reduced_chi2(), 1.6);
  ASSERT_TRUE(fit.collapse_S);
  EXPECT_LT(fit.collapse_S->value, 3.0);
}

TEST(LiquidCollapse, ErrorsAreHonestOverRepeatedNoiseDraws) {
  synth::LiquidTruth t;
  std::mt19937_64 rng(42);
  LiquidCollapseOptions o;
  o.bootstrap = 0;
  const int draws = 150;
  int c_phi = 0, c_B = 0, c_lambda = 0, n = 0;
  for (int k = 0; k < draws; ++k) {
    auto fit = fit_liquid_collapse(synth::liquid_data(t, rng), o);
    if (fit.failure) continue;
    ++n;
    c_phi += pull(fit.per_mu[2].phi_L, t.phi_L[2]) < 1;
    c_B += pull(*fit.per_mu[1].B_S, t.B_S[1]) < 1;
    c_lambda += pull(fit.lambda, t.lambda) < 1;
  }
  ASSERT_EQ(n, draws);
  for (int c : {c_phi, c_B, c_lambda}) {
    const double rate = double(c) / n;
    EXPECT_GT(rate, 0.56);
    EXPECT_LT(rate, 0.81);
  }
}

TEST(LiquidCollapse, FixedLambdaIsHeld) {
  synth::LiquidTruth t;
  std::mt19937_64 rng(43);
  LiquidCollapseOptions o;
  o.bootstrap = 0;
  o.fixed_lambda = 4.0;
  auto fit = fit_liquid_collapse(synth::liquid_data(t, rng), o);
  ASSERT_FALSE(fit.failure);
  EXPECT_TRUE(fit.lambda.fixed);
  for (std::size_t m = 0; m < t.mu.size(); ++m) EXPECT_LT(pull(fit.per_mu[m].phi_L, t.phi_L[m]), 3.0);
}

TEST(LiquidCollapse, OnePhiPerMuIsAMessageNotANumber) {
  synth::LiquidTruth t;
  t.y = {0.02};
  t.rates = {1e-6, 1e-5, 1e-4};
  std::mt19937_64 rng(44);
  auto fit = fit_liquid_collapse(synth::liquid_data(t, rng), {});
  ASSERT_TRUE(fit.failure);
  ASSERT_FALSE(fit.not_fitted.empty());
  EXPECT_NE(fit.not_fitted[0].reason.find("2 or more phi"), std::string::npos);
}
