// The cost rules against the protocols' own length formulas (docs/MODEL.md section 4).
#include <gtest/gtest.h>

#include <cmath>

#include "farm/cost.hpp"

using namespace granular;
using namespace granular::farm;

TEST(Cost, SllodRunsStrainOverRateDt) {
  const RunConfig c = parse_config("", "t", {"system.N=1000", "protocol.shear_rate=1e-3", "protocol.strain=1.0"});
  const RunCost r = estimate_cost(c, {});
  EXPECT_EQ(r.steps, 20000);  // 1 / (1e-3 x 0.05)
  EXPECT_DOUBLE_EQ(r.particle_steps, 2e7);
  EXPECT_EQ(estimate_cost(parse_config("", "t", {"protocol.steps=777"}), {}).steps, 777);
}

TEST(Cost, SweepIsTheGeometricSumOverBothBranches) {
  // Paper: rates 5e-4 a^-k, a = 10^0.1, k = 0..20 down then up, wait 0.4 + measure 2.0.
  const RunConfig c = parse_config("", "t", {"protocol.kind=\"sweep\""});
  const RunCost r = estimate_cost(c, {});
  const double a = std::pow(10.0, 0.1), r0 = 5e-4, dt = 0.05;
  const int ns = 20;
  const double exact = 2.0 * 2.4 / (r0 * dt) * (std::pow(a, ns + 1) - 1.0) / (a - 1.0);
  // Each of the 2 x 21 windows rounds its wait and measure steps to integers.
  EXPECT_NEAR(double(r.steps), exact, 2.0 * 21 * 2 * 0.5 + 1e-6 * exact);
  EXPECT_GT(r.steps, 5e7);  // the slowest rate alone: 2.4 / (5e-6 x 0.05) = 9.6e6 per branch
}

TEST(Cost, StressAndQuasistatic) {
  const RunConfig sc = parse_config("", "t", {"protocol.kind=\"stress\"", "protocol.initial_shear_rate=1e-4",
                                              "protocol.strain=0.5", "system.N=100"});
  EXPECT_EQ(estimate_cost(sc, {}).steps, 100000);
  const RunConfig qs = parse_config("", "t", {"protocol.kind=\"quasistatic\"", "protocol.strain_step=1e-4",
                                              "protocol.strain=0.1"});
  CostInputs in;
  in.quasistatic_relax_steps = 50;
  EXPECT_EQ(estimate_cost(qs, in).steps, 1000 * 50);
  in.quasistatic_relax_steps = 1e9;  // capped by relax_max_steps
  EXPECT_EQ(estimate_cost(qs, in).steps, 1000 * qs.protocol.relax_max_steps);
}
