// SC (docs/MODEL.md section 4.3): d(rate)/dt = (S0 - S)/Q drives the shear rate to the value at
// which the flow carries S0; in the steady state the time mean of S is S0.
#include <gtest/gtest.h>

#include <cmath>

#include "protocol_test_util.hpp"

namespace granular {
namespace {

// Frictionless grains at phi = 0.80 (below jamming): S0 = 1e-4 is reached at a finite rate
// (about 2.3e-3 here), away from the initial 1e-3. Q = 100 makes the controller time
// Q rate / (2 S0) ~ 1e3 comparable to the flow's own response, so it settles within 1e5 steps.
TEST(StressControl, ConvergesToSteadyRateWithMeanStressAtTarget) {
  const std::string path = test::temp_path("sc.h5");
  const RunConfig c = parse_config(R"(
[system]
N = 128
phi = 0.80
seed = 5
[contact]
mu = 0.0
[protocol]
kind = "stress"
steps = 200000
warmup_steps = 100000
target_stress = 1e-4
Q = 100
initial_shear_rate = 1e-3
[output]
series_interval = 100
)",
                                   "sc test");
  ASSERT_EQ(test::run_config(c, path), 0);
  const double S = test::summary(path, "S_mean"), S_err = test::summary(path, "S_err");
  ASSERT_GT(S_err, 0.0);
  EXPECT_LT(std::fabs(S - 1e-4), 3 * S_err) << "S = " << S << " +- " << S_err;
  EXPECT_LT(S_err, 0.2e-4);  // the test resolves S0
  // Steady rate: the means of the two halves of the window agree within 6 % (about 3 sigma
  // of the half means for this N; a drifting rate moves by far more), and the rate
  // moved away from its initial value (the control acted).
  h5md::Reader r(path);
  const auto rate = r.series("shear_rate");
  double a = 0, b = 0;
  std::size_t na = 0, nb = 0;
  for (std::size_t k = 0; k < rate.value.size(); ++k) {
    if (rate.step[k] < 100000) continue;
    if (rate.step[k] < 150000) a += rate.value[k], ++na;
    else b += rate.value[k], ++nb;
  }
  ASSERT_GT(na, 100u);
  ASSERT_GT(nb, 100u);
  a /= double(na);
  b /= double(nb);
  EXPECT_NEAR(a, b, 0.06 * a);
  EXPECT_GT(a, 1.3e-3);
  EXPECT_NEAR(test::summary(path, "shear_rate_mean"), 0.5 * (a + b), 0.01 * a);
}

// The controller's law itself (docs/MODEL.md section 4.3), step by step: with a row after every
// step, the rate of row k+1 must be the rate of row k plus dt (S0 - S_k)/Q, S_k the row's
// shear stress (-virial_xy/V of the contact forces, docs/MODEL.md section 5). The increments are
// computed here from the recorded series: a wrong sign, gain, stress or an integral term fails.
TEST(StressControl, RateFollowsTheControlLawStepByStep) {
  const std::string path = test::temp_path("sc_law.h5");
  const double S0 = 1e-4, Q = 100;
  const RunConfig c = parse_config(R"(
[system]
N = 64
phi = 0.80
seed = 7
[contact]
mu = 0.5
[protocol]
kind = "stress"
steps = 400
warmup_steps = 0
target_stress = 1e-4
Q = 100
initial_shear_rate = 1e-3
[output]
series_interval = 1
)",
                                   "sc law test");
  ASSERT_EQ(test::run_config(c, path), 0);
  h5md::Reader r(path);
  const double dt = r.run_number("dt");
  const auto rate = r.series("shear_rate"), S = r.series("shear_stress");
  ASSERT_EQ(rate.value.size(), 401u);
  ASSERT_EQ(S.step, rate.step);
  double moved = 0, worst = 0;
  std::size_t checked = 0, broken = 0;
  std::string first;
  for (std::size_t k = 1; k + 1 < rate.value.size(); ++k) {
    ASSERT_EQ(rate.step[k + 1], rate.step[k] + 1);
    const double increment = dt * (S0 - S.value[k]) / Q;
    const double residual = rate.value[k + 1] - (rate.value[k] + increment);
    worst = std::max(worst, std::fabs(residual) / std::fabs(increment));
    if (std::fabs(residual) > 1e-9 * std::fabs(increment) + 1e-15 * std::fabs(rate.value[k]) && broken++ == 0)
      first = "step " + std::to_string(rate.step[k]) + ": rate " + std::to_string(rate.value[k]) + " -> " +
              std::to_string(rate.value[k + 1]) + ", residual " + std::to_string(residual) + " for an increment " +
              std::to_string(increment);
    moved += std::fabs(increment);
    ++checked;
  }
  EXPECT_EQ(broken, 0u) << "steps off the law, first: " << first;
  std::printf("%zu steps checked, worst residual %.2g of the increment\n", checked, worst);
  EXPECT_GT(moved, 1e-3 * 1e-3) << "the stress must differ from S0 so that the law is tested";
}

}  // namespace
}  // namespace granular
