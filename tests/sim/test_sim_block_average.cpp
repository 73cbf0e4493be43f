// Block averaging of a correlated series (sim/observe/block_average.hpp, Flyvbjerg &
// Petersen 1989) on planted series whose standard error of the mean is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/core/initial_state.hpp"
#include "sim/observe/block_average.hpp"

using namespace granular;

namespace {
// AR(1) with unit variance: x_t = a x_{t-1} + sqrt(1 - a^2) e_t. For n >> 1/(1 - a) the
// variance of the mean of n values is (1/n) (1 + a) / (1 - a).
std::vector<double> ar1(std::size_t n, double a, double mean, std::uint64_t seed) {
  SplitMix64 rng{seed};
  auto normal = [&] {  // Box-Muller: portable, unlike std::normal_distribution
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  };
  std::vector<double> x(n);
  double v = normal();
  for (auto& xi : x) {
    v = a * v + std::sqrt(1 - a * a) * normal();
    xi = mean + v;
  }
  return x;
}
}  // namespace

TEST(BlockAverage, UncorrelatedSeriesHasTheNaiveError) {
  const std::size_t n = 1 << 16;
  for (std::uint64_t seed : {1, 2, 3}) {
    const BlockAverage b = block_average(ar1(n, 0.0, 3.0, seed));
    const double expected = 1.0 / std::sqrt(double(n));
    EXPECT_NEAR(b.mean, 3.0, 4 * expected);
    EXPECT_NEAR(b.stderr_, expected, 0.15 * expected) << "seed " << seed;
    EXPECT_LE(b.block_size, 64u);
  }
}

TEST(BlockAverage, CorrelatedSeriesErrorGrowsToTheTrueValue) {
  const std::size_t n = 1 << 17;
  for (double a : {0.9, 0.98}) {
    const double expected = std::sqrt((1 + a) / (1 - a) / double(n));
    for (std::uint64_t seed : {4, 5}) {
      const BlockAverage b = block_average(ar1(n, a, -1.0, seed));
      EXPECT_NEAR(b.mean, -1.0, 5 * expected);
      EXPECT_NEAR(b.stderr_, expected, 0.3 * expected) << "a " << a << " seed " << seed;
      EXPECT_GE(b.block_size, 16u) << "a " << a;  // blocks longer than the correlation time
      EXPECT_GE(b.blocks, 8u);
      EXPECT_EQ(b.block_size * b.blocks, n);
    }
  }
}

TEST(BlockAverage, ConstantAndTinySeries) {
  const BlockAverage c = block_average(std::vector<double>(100, 2.5));
  EXPECT_DOUBLE_EQ(c.mean, 2.5);
  EXPECT_NEAR(c.stderr_, 0.0, 1e-15);
  EXPECT_EQ(block_average({}).blocks, 0u);
  const BlockAverage two = block_average({1.0, 3.0});
  EXPECT_DOUBLE_EQ(two.mean, 2.0);
  EXPECT_DOUBLE_EQ(two.stderr_, 1.0);  // sample sd sqrt(2) over sqrt(2)
}
