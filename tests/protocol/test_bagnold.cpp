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
    // The rates are the sweep's (docs/MODEL.md section 4.4: rate_max a^-k), not what the test assumed.
    for (std::size_t k = 0; k < rate.size(); ++k) {
      const double expected = 1e-2 * std::pow(1.7782794100389228, -double(branch == 0 ? k : 4 - k));
      EXPECT_NEAR(rate[k], expected, 1e-9 * expected) << "branch " << branch << " point " << k;
    }
    const double e = fitted_exponent(rate, S);
    // Without a fit: the Bagnold coefficient S / rate^2 is the same at every rate (a decade
    // of rate; S ~ rate, Newtonian, would spread it by a factor 10).
    double bmin = 1e300, bmax = 0;
    for (std::size_t k = 0; k < rate.size(); ++k) {
      bmin = std::min(bmin, S[k] / (rate[k] * rate[k]));
      bmax = std::max(bmax, S[k] / (rate[k] * rate[k]));
    }
    std::printf("branch %d: S ~ rate^%.3f, S/rate^2 from %.4g to %.4g\n", branch, e, bmin, bmax);
    EXPECT_NEAR(e, 2.0, 0.15) << "branch " << branch;
    EXPECT_LT(bmax / bmin, 1.6) << "branch " << branch;
    EXPECT_GT(bmin, 0.0);
  }
}

}  // namespace
}  // namespace granular
