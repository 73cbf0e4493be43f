#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/low_shear.hpp"
#include "analysis/run_reader.hpp"
#include "fixtures.hpp"

using namespace granular;
using namespace granular::analysis;

TEST(RunReader, SummaryAndParametersAreRead) {
  const std::string dir = synth::fresh_dir("reader_summary");
  synth::write_summary_run(dir + "/sl.h5", synth::run_header(2.0, 0.8, "sllod", 5e-6), synth::summary(1e-3, 2e-5, 4e-3, 3e-5, 3.4, 0.01));
  auto d = read_run(dir + "/sl.h5");
  EXPECT_EQ(d.mu, 2.0);
  EXPECT_EQ(d.phi, 0.8);
  EXPECT_EQ(d.N, 1000);
  ASSERT_EQ(d.points.size(), 1u);
  EXPECT_EQ(d.points[0].method, Method::sllod);
  EXPECT_EQ(d.points[0].rate, 5e-6);
  EXPECT_EQ(d.points[0].S.value, 1e-3);
  EXPECT_EQ(d.points[0].P.error, 3e-5);
  EXPECT_EQ(d.points[0].block_size, 16u);
}

// Without a summary the reader block-averages the series after protocol.warmup_strain.
TEST(RunReader, SeriesFallbackDiscardsTheWarmupAndBlockAverages) {
  const std::string dir = synth::fresh_dir("reader_series");
  auto h = synth::run_header(0.2, 0.84, "sllod", 1e-4, 0,
                               {{"shear_stress", "k_n/sigma_0"}, {"pressure", "k_n/sigma_0"}, {"strain", "1"}},
                               "[protocol]\nwarmup_strain = 2.0\n");
  std::mt19937_64 rng(51);
  std::normal_distribution<double> g(0.0, 1.0);
  {
    h5md::Writer w(dir + "/series.h5", h);
    const int rows = 4096;
    for (int k = 0; k < rows; ++k) {
      const double strain = 4.0 * k / rows;
      // warm-up (strain < 2): far off the steady state, which must be discarded
      const double S = strain < 2.0 ? 1.0 : 2e-3 + 1e-4 * g(rng);
      w.add_series(k, 0.05 * k, {S, strain < 2.0 ? 1.0 : 5e-3 + 1e-4 * g(rng), strain});
    }
    w.commit();
  }
  auto d = read_run(dir + "/series.h5");
  ASSERT_EQ(d.points.size(), 1u);
  const auto& p = d.points[0];
  EXPECT_NEAR(p.S.value, 2e-3, 3 * p.S.error);
  EXPECT_NEAR(p.S.error, 1e-4 / std::sqrt(2048.0), 0.3 * 1e-4 / std::sqrt(2048.0));
  EXPECT_NEAR(p.P.value, 5e-3, 3 * p.P.error);
  EXPECT_GE(p.block_size, 1u);
}

TEST(RunReader, MissingParametersNameTheFile) {
  const std::string dir = synth::fresh_dir("reader_bad");
  auto h = synth::run_header(0.2, 0.84, "sllod", 1e-4);
  h.run_numbers.erase("mu");
  synth::write_summary_run(dir + "/bad.h5", h, synth::summary(1, 0.1, 1, 0.1));
  try {
    read_run(dir + "/bad.h5");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos);
  }
}

TEST(LowShear, ThreeMethodsPerStatePoint) {
  std::vector<StatePoint> pts(3);
  pts[0].method = Method::sllod, pts[0].rate = 5e-5, pts[0].S = {2e-3, 1e-5}, pts[0].P = {1e-2, 1e-5};
  pts[1].method = Method::sllod, pts[1].rate = 5e-6, pts[1].S = {1e-3, 1e-5}, pts[1].P = {8e-3, 1e-5};
  pts[2].method = Method::stress, pts[2].rate = 1e-8, pts[2].S = {1e-7, 1e-9}, pts[2].P = {7.9e-3, 1e-5};
  for (auto& p : pts) p.mu = 2.0, p.phi = 0.8;
  std::vector<QsSample> qs(4);
  for (int i = 0; i < 4; ++i) qs[i].mu = 2.0, qs[i].phi = 0.8, qs[i].S = {1e-3 + 1e-4 * i, 0}, qs[i].P = {8e-3, 0};
  auto L = low_shear_limits(pts, qs);
  ASSERT_EQ(L.size(), 1u);
  ASSERT_TRUE(L[0].SL && L[0].QS && L[0].SC);
  EXPECT_EQ(L[0].SL->rate, 5e-6);  // the smallest SL rate
  EXPECT_EQ(L[0].SL->S.value, 1e-3);
  EXPECT_NEAR(L[0].QS->S.value, 1.15e-3, 1e-12);
  // sample sd of {0,1,2,3} * 1e-4 is 1.29e-4; over sqrt(4)
  EXPECT_NEAR(L[0].QS->S.error, std::sqrt(5.0 / 3.0) * 1e-4 / 2, 1e-12);
  EXPECT_EQ(L[0].SC->P.value, 7.9e-3);
}

// Issue 6/21: the three methods meet at one (mu, phi) even when one file states phi as a
// computed 0.7 + 0.1 (!= 0.8 in binary) and the others as a typed 0.8.
TEST(LowShear, MethodsMeetAtOnePhiStatedDifferently) {
  std::vector<StatePoint> pts(2);
  pts[0].method = Method::sllod, pts[0].rate = 5e-6, pts[0].S = {1e-3, 1e-5}, pts[0].P = {8e-3, 1e-5};
  pts[1].method = Method::stress, pts[1].rate = 1e-8, pts[1].S = {1e-7, 1e-9}, pts[1].P = {7.9e-3, 1e-5};
  for (auto& p : pts) p.mu = 2.0, p.phi = 0.8;
  std::vector<QsSample> qs(2);
  for (auto& q : qs) q.mu = 2.0, q.phi = 0.7 + 0.1, q.S = {1e-3, 1e-5}, q.P = {8e-3, 1e-5};
  ASSERT_NE(qs[0].phi, 0.8);
  auto L = low_shear_limits(pts, qs);
  ASSERT_EQ(L.size(), 1u);
  EXPECT_TRUE(L[0].SL && L[0].QS && L[0].SC);
}

TEST(MacroscopicFriction, RatioAndPropagatedError) {
  FlowCurve c;
  c.mu = 2.0, c.phi = 0.8, c.branch = Branch::solid;
  StatePoint p;
  p.rate = 5e-6, p.S = {3e-3, 3e-5}, p.P = {1e-2, 1e-4};
  c.points = {p};
  auto f = macroscopic_friction({c});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].ratio.value, 0.3, 1e-12);
  EXPECT_NEAR(f[0].ratio.error, 0.3 * std::sqrt(2.0) * 0.01, 1e-12);
  EXPECT_EQ(f[0].branch, Branch::solid);
}

TEST(MacroscopicFriction, LevelIsTheWeightedMeanAndFlagsAPhiDependence) {
  std::vector<MacroscopicFriction> flat, sloped;
  for (int k = 0; k < 5; ++k) {
    flat.push_back({2.0, 0.8 + 0.01 * k, 5e-6, Branch::solid, {0.3, 0.003}});
    sloped.push_back({2.0, 0.8 + 0.01 * k, 5e-6, Branch::solid, {0.3 + 0.03 * k, 0.003}});
  }
  auto a = friction_levels(flat);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0].mean.value, 0.3, 1e-12);
  EXPECT_NEAR(a[0].mean.error, 0.003 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(a[0].constancy.chi2, 0.0, 1e-12);
  EXPECT_EQ(a[0].constancy.ndf, 4);
  EXPECT_GT(friction_levels(sloped)[0].constancy.reduced_chi2(), 50.0);
}

// With from_series every sweep row is block-averaged over its own strain window.
TEST(RunReader, SweepRowsFromTheSeriesUseEachRowsWindow) {
  const std::string dir = synth::fresh_dir("reader_sweep_series");
  auto h = synth::run_header(2.0, 0.79, "sweep", 1e-3, 0,
                             {{"shear_stress", "k_n/sigma_0"}, {"pressure", "k_n/sigma_0"}, {"strain", "1"}});
  std::mt19937_64 rng(52);
  std::normal_distribution<double> g(0.0, 1.0);
  h5md::Writer w(dir + "/sweep.h5", h);
  // Two rates, each waited on over strain [2k, 2k + 1) and measured over [2k + 1, 2k + 2).
  const double S_planted[2] = {3e-3, 1e-3};
  h5md::Table t;
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 2000; ++i) {
      const double strain = 2 * k + i / 1000.0;
      const bool measuring = strain >= 2 * k + 1;
      w.add_series(k * 2000 + i, 0, {measuring ? S_planted[k] + 1e-4 * g(rng) : 1.0, 2e-2 + 1e-4 * g(rng), strain});
    }
    for (auto [c, v] : std::map<std::string, double>{{"branch", 0}, {"index", k}, {"shear_rate", 1e-3 / (k + 1)},
                                                     {"S", -1}, {"S_err", 0}, {"P", -1}, {"P_err", 0},
                                                     {"strain_begin", 2 * k + 1}, {"strain_end", 2 * k + 1.999},
                                                     {"block_size", 1}})
      t.columns[c].push_back(v);
  }
  w.set_table("sweep", t);
  w.commit();
  ReadOptions o;
  o.from_series = true;
  auto d = read_run(dir + "/sweep.h5", o);
  ASSERT_EQ(d.points.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(d.points[k].S.value, S_planted[k], 3 * d.points[k].S.error);
    EXPECT_NEAR(d.points[k].S.error, 1e-4 / std::sqrt(1000.0), 0.3 * 1e-4 / std::sqrt(1000.0));
    EXPECT_NEAR(d.points[k].P.value, 2e-2, 3 * d.points[k].P.error);
  }
  EXPECT_EQ(read_run(dir + "/sweep.h5").points[0].S.value, -1);  // by default the table is taken as written
}
