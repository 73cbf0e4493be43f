// The hysteresis sweep visits gamma_dot_k = gamma_dot_0 a^-k, k = 0..N_s then N_s..0, with
// N_s = 2 ln 10 / ln a for the paper's 5e-4 .. 5e-6 (docs/MODEL.md section 4.4), and its file
// table follows the visiting order with contiguous windows and one snapshot per window.
#include <gtest/gtest.h>

#include <cmath>

#include "protocol_test_util.hpp"
#include "sim/protocol/sweep.hpp"

namespace granular {
namespace {

void expect_paper_sweep(double a) {
  const int ns = static_cast<int>(std::llround(2 * std::log(10.0) / std::log(a)));
  const auto pts = sweep_points(5e-4, 5e-6, a);
  ASSERT_EQ(pts.size(), std::size_t(2 * (ns + 1)));
  for (int k = 0; k <= ns; ++k) {
    const auto& down = pts[std::size_t(k)];
    const auto& up = pts[std::size_t(2 * ns + 1 - k)];
    EXPECT_EQ(down.branch, 0);
    EXPECT_EQ(up.branch, 1);
    EXPECT_EQ(down.index, k);
    EXPECT_EQ(up.index, k);
    EXPECT_NEAR(down.shear_rate, 5e-4 * std::pow(a, -k), 1e-12 * down.shear_rate);
    EXPECT_EQ(up.shear_rate, down.shear_rate);
  }
  // Monotonic down, then up, from 5e-4 to 5e-6 and back.
  for (int k = 1; k <= ns; ++k) EXPECT_LT(pts[std::size_t(k)].shear_rate, pts[std::size_t(k - 1)].shear_rate);
  for (std::size_t k = std::size_t(ns) + 2; k < pts.size(); ++k) EXPECT_GT(pts[k].shear_rate, pts[k - 1].shear_rate);
  EXPECT_NEAR(pts[std::size_t(ns)].shear_rate, 5e-6, 1e-12);
}

TEST(SweepPoints, PaperFactorTenToTheTenth) {
  expect_paper_sweep(std::pow(10.0, 0.1));  // N_s = 20: 42 points
  EXPECT_EQ(sweep_points(5e-4, 5e-6, std::pow(10.0, 0.1)).size(), 42u);
}

TEST(SweepPoints, PaperFactorTenToTheTwentieth) {
  expect_paper_sweep(std::pow(10.0, 0.05));  // N_s = 40: 82 points
  EXPECT_EQ(sweep_points(5e-4, 5e-6, std::pow(10.0, 0.05)).size(), 82u);
}

TEST(SweepPoints, RefusesRatesThatAreNotAPowerOfTheFactor) {
  EXPECT_THROW(sweep_points(5e-4, 4e-6, std::pow(10.0, 0.1)), std::runtime_error);
}

TEST(Sweep, FileTableFollowsTheVisitingOrder) {
  const std::string path = test::temp_path("sweep_table.h5");
  const RunConfig c = parse_config(R"(
[system]
N = 64
phi = 0.75
seed = 2
[contact]
mu = 0.5
[protocol]
kind = "sweep"
rate_max = 1e-2
rate_min = 2.5e-3
step_factor = 2.0
wait_strain = 0.1
measure_strain = 0.3
[output]
series_interval = 10
snapshot_interval = 1000
)",
                                   "sweep table test");
  ASSERT_EQ(test::run_config(c, path), 0);
  h5md::Reader r(path);
  ASSERT_TRUE(r.has_table("sweep"));
  const h5md::Table t = r.table("sweep");
  const auto& col = t.columns;
  const double rates[] = {1e-2, 5e-3, 2.5e-3, 2.5e-3, 5e-3, 1e-2};
  const double index[] = {0, 1, 2, 2, 1, 0};
  ASSERT_EQ(col.at("shear_rate").size(), 6u);
  double strain_end_before = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(col.at("branch")[k], k < 3 ? 0.0 : 1.0);
    EXPECT_EQ(col.at("index")[k], index[k]);
    EXPECT_NEAR(col.at("shear_rate")[k], rates[k], 1e-15);
    // Windows: wait 0.1 after the previous window, then measure 0.3 (to one step of strain).
    const double tol = rates[k] * 0.05 + 1e-12;
    EXPECT_NEAR(col.at("strain_begin")[k] - strain_end_before, 0.1, tol);
    EXPECT_NEAR(col.at("strain_end")[k] - col.at("strain_begin")[k], 0.3, tol);
    strain_end_before = col.at("strain_end")[k];
    // The frame closing the window is a snapshot at its end, at that rate.
    const h5md::Frame f = r.frame(static_cast<long>(col.at("frame")[k]));
    EXPECT_DOUBLE_EQ(f.strain, col.at("strain_end")[k]);
    EXPECT_DOUBLE_EQ(f.shear_rate, rates[k]);
    EXPECT_GT(col.at("S")[k], 0.0);
    EXPECT_GT(col.at("S_err")[k], 0.0);
    EXPECT_GE(col.at("block_size")[k], 1.0);
  }
  // The table's S is the mean of the series rows inside the window.
  const auto S = r.series("shear_stress"), g = r.series("strain");
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < S.value.size(); ++k)
    if (g.value[k] > col.at("strain_begin")[4] + 1e-12 && g.value[k] <= col.at("strain_end")[4] + 1e-12)
      sum += S.value[k], ++n;
  ASSERT_GT(n, 10u);
  EXPECT_NEAR(col.at("S")[4], sum / double(n), 1e-12 * std::fabs(sum / double(n)));
}

}  // namespace
}  // namespace granular
