#include <gtest/gtest.h>

#include <cmath>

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

namespace {
// Flow curves that leave the Bagnold regime at fast rates: S = B C rate^2 y^-4 / (1 + rate / r_c),
// r_c = 0.3 y^2 (the closer to phi_L, the earlier the crossover), rates 10^-6.5 .. 10^-3.
std::vector<FlowCurve> crossover_curves(double rel, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  std::vector<FlowCurve> out;
  const double mus[] = {0.0, 1.0}, phi_L[] = {0.845, 0.81}, B[] = {1.0, 3.0};
  for (int m = 0; m < 2; ++m)
    for (double y : {0.01, 0.02, 0.035, 0.05, 0.08}) {
      FlowCurve c;
      c.mu = mus[m], c.phi = phi_L[m] - y, c.branch = Branch::liquid;
      for (int k = 0; k <= 14; ++k) {
        StatePoint p;
        p.mu = c.mu, p.phi = c.phi, p.branch = c.branch, p.rate = std::pow(10.0, -6.5 + 0.25 * k);
        const double base = p.rate * p.rate * std::pow(y, -4.0) / (1 + p.rate / (0.3 * y * y));
        const double S = B[m] * 2e-3 * base * std::exp(rel * g(rng)), P = B[m] * 6e-3 * base * std::exp(rel * g(rng));
        p.S = {S, rel * S}, p.P = {P, rel * P};
        c.points.push_back(p);
      }
      out.push_back(c);
    }
  return out;
}
}  // namespace

// Issue 23 item 3: only the Bagnold regime enters. With every point (the old rule) the rate^2
// law misfits; the automatic selection recovers the planted lambda = 4 with chi^2 / ndf ~ 1
// and reports every fast point it left out; --liquid-max-rate still overrides the test.
TEST(LiquidCollapse, OnlyTheBagnoldRegimeEnters) {
  std::mt19937_64 rng(5);
  const auto curves = crossover_curves(0.01, rng);
  LiquidCollapseOptions o;
  o.bootstrap = 0;
  const auto sel = select_liquid_points(curves, {});
  ASSERT_FALSE(sel.excluded.empty());
  for (const auto& x : sel.excluded) {
    EXPECT_GT(x.rate, 0.3 * std::pow(0.845 - x.phi, 2) * 0.05 * (x.mu > 0 ? 0 : 1)) << x.phi << " " << x.rate;
    EXPECT_NE(x.reason.find("Bagnold"), std::string::npos) << x.reason;
  }
  for (const auto& p : sel.points) {  // kept points: within the regime, rate << r_c
    const double y = (p.mu > 0 ? 0.81 : 0.845) - p.phi;
    EXPECT_LT(p.rate / (0.3 * y * y), 0.6) << "phi " << p.phi << " rate " << p.rate;
  }
  auto fit = fit_liquid_collapse(sel.points, o);
  ASSERT_FALSE(fit.failure) << *fit.failure;
  EXPECT_LT(pull(fit.lambda, 4.0), 3.0) << fit.lambda.value << " +- " << fit.lambda.error;
  EXPECT_LT(std::abs(fit.lambda.value - 4.0), 0.3);

  const auto all = select_liquid_points(curves, {1e-7, 0.1, 1.0});  // override: every rate up to 1
  EXPECT_TRUE(all.excluded.empty());
  auto biased = fit_liquid_collapse(all.points, o);
  ASSERT_FALSE(biased.failure);
  // The rate^2 law imposed on every rate misfits (reduced chi^2 >> 1) and its errors balloon.
  EXPECT_GT(biased.quality.reduced_chi2(), 20.0);
  EXPECT_GT(biased.lambda.error, 5 * fit.lambda.error);
  EXPECT_LT(fit.quality.reduced_chi2(), biased.quality.reduced_chi2() / 5);
}
