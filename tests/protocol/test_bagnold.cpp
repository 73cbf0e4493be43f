// Frictionless grains well below jamming flow in the Bagnold regime, S ~ rate^2 (the
// collisional stress of hard grains: the only time scale is 1/rate). A sweep over one decade
// of rate must show the exponent 2 +- 0.15 on both branches: a check of the SLLOD drive, the
// contact stress and the sweep together. phi = 0.70 rather than a gas: with the paper's
// damping the restitution coefficient is about exp(-pi) ~ 0.04, and a dilute gas of such grains
// clusters (exponent 1.6-1.8 measured at phi = 0.5); at 0.70 the scaling is clean
// (measured: 2.08 decreasing, 2.05 increasing).
#include <gtest/gtest.h>

#include <cmath>

#include "protocol_test_util.hpp"

namespace granular {
namespace {

// Least-squares slope of log S against log rate.
double fitted_exponent(const std::vector<double>& rate, const std::vector<double>& S) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(rate.size());
  for (std::size_t k = 0; k < rate.size(); ++k) {
    const double x = std::log(rate[k]), y = std::log(S[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Bagnold, FrictionlessFluidStressScalesAsRateSquared) {
  const std::string path = test::temp_path("bagnold.h5");
  const RunConfig c = parse_config(R"(
[system]
N = 256
phi = 0.70
seed = 11
[contact]
mu = 0.0
[protocol]
kind = "sweep"
rate_max = 1e-2
rate_min = 1e-3
step_factor = 1.7782794100389228
[output]
series_interval = 20
)",
                                   "bagnold test");
  ASSERT_EQ(test::run_config(c, path), 0);
  h5md::Reader r(path);
  const auto t = r.table("sweep");
  for (int branch = 0; branch < 2; ++branch) {
    std::vector<double> rate, S;
    for (std::size_t k = 0; k < t.columns.at("S").size(); ++k)
      if (t.columns.at("branch")[k] == branch) {
        rate.push_back(t.columns.at("shear_rate")[k]);
        S.push_back(t.columns.at("S")[k]);
      }
    ASSERT_EQ(rate.size(), 5u);
    const double e = fitted_exponent(rate, S);
    std::printf("branch %d: S ~ rate^%.3f\n", branch, e);
    EXPECT_NEAR(e, 2.0, 0.15) << "branch " << branch;
  }
}

TEST(Bagnold, ExponentFitRecoversPlantedPowerLaw) {
  EXPECT_NEAR(fitted_exponent({1e-3, 2e-3, 4e-3}, {3e-6, 1.2e-5, 4.8e-5}), 2.0, 1e-12);
}

}  // namespace
}  // namespace granular
