#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/block_average.hpp"

using namespace granular::analysis;

namespace {
// AR(1): x_t = a x_{t-1} + sqrt(1 - a^2) e_t, unit variance; the variance of the mean of n
// rows is (1/n) (1 + a) / (1 - a) for n >> 1 / (1 - a).
std::vector<double> ar1(std::size_t n, double a, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double v = g(rng);
  for (auto& xi : x) xi = v = a * v + std::sqrt(1 - a * a) * g(rng);
  return x;
}
}  // namespace

TEST(BlockAverage, IndependentRowsGiveTheNaiveError) {
  std::mt19937_64 rng(1);
  auto x = ar1(1 << 14, 0.0, rng);
  auto b = block_average(x);
  EXPECT_TRUE(b.converged);
  EXPECT_LE(b.block_size, 4u);
  EXPECT_NEAR(b.error, 1.0 / std::sqrt(double(x.size())), 0.1 / std::sqrt(double(x.size())));
}

TEST(BlockAverage, CorrelatedRowsGiveTheCorrelatedError) {
  std::mt19937_64 rng(2);
  const double a = 0.9;
  const std::size_t n = 1 << 15;
  auto x = ar1(n, a, rng);
  auto b = block_average(x);
  const double truth = std::sqrt((1 + a) / (1 - a) / double(n));
  EXPECT_TRUE(b.converged);
  EXPECT_GE(b.block_size, 16u);  // longer than the correlation time ~ 10 rows
  EXPECT_NEAR(b.error, truth, 0.2 * truth);
}

TEST(BlockAverage, ErrorsCoverTheTrueMeanAtTheNominalRate) {
  std::mt19937_64 rng(3);
  const int draws = 300;
  int covered = 0;
  for (int k = 0; k < draws; ++k) {
    auto x = ar1(1 << 12, 0.8, rng);
    auto b = block_average(x);
    covered += std::abs(b.mean) < b.error ? 1 : 0;  // the true mean is 0
  }
  const double rate = double(covered) / draws;
  EXPECT_GT(rate, 0.58);  // nominal 0.683, +- 3 binomial sd
  EXPECT_LT(rate, 0.78);
}

TEST(BlockAverage, RefusesTooFewValues) { EXPECT_THROW(block_average({1.0}), std::invalid_argument); }

// Issue 23 item 7: the run summary (sim/observe/block_average.hpp) and `granular fit` use the
// one rule: the same series gives the same mean, error and block size in both.
#include "sim/observe/block_average.hpp"
TEST(BlockAverage, TheRunSummaryAndTheFitAgree) {
  for (double a : {0.0, 0.5, 0.9, 0.99}) {
    std::mt19937_64 rng(17);
    const auto x = ar1(5000, a, rng);
    const auto fit = block_average(x);
    const auto run = granular::block_average(x);
    EXPECT_EQ(run.mean, fit.mean) << a;
    EXPECT_EQ(run.stderr_, fit.error) << a;
    EXPECT_EQ(run.block_size, fit.block_size) << a;
  }
}
