// A user's plain runs (issue 23 item 5): five single-rate SL runs, N = 256, mu = 0,
// phi = 0.85-0.89, rate 1e-4, run by the simulator and given to `granular fit`'s analysis.
// Each run is branch `steady` (no history); jammed steady states above phi_C are solid-branch
// states (docs/ANALYSIS.md "Which points enter"), so phi_S(0) must come out near the 2D
// frictionless jamming point 0.84 (docs/MODEL.md 7; independent of this code), with an error bar.
// Also: a run shorter than its warm-up has no measuring window, and says so.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fmt/format.h>

#include "analysis/run_fit.hpp"
#include "h5md.hpp"
#include "sim/config/config.hpp"
#include "sim/protocol/protocols.hpp"
#include "sim/protocol/run_driver.hpp"

using namespace granular;
using namespace granular::analysis;

namespace {

std::string dir_of(const std::string& name) {
  auto d = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

void run(const std::string& toml, const std::string& path) {
  RunOptions o;
  o.output = path, o.threads = 1, o.quiet = true, o.overwrite = true;
  RunDriver d(parse_config(toml, path), o);
  ASSERT_TRUE(d.prepare());
  ASSERT_EQ(run_protocol(d), 0);
}

std::string sl_config(double phi, double strain, double warmup, const std::string& extra = "") {
  return fmt::format(R"([system]
N = 256
phi = {}
seed = 3
[contact]
mu = 0.0
[protocol]
kind = "sllod"
shear_rate = 1e-4
strain = {}
warmup_strain = {}
{}
[output]
series_interval = 50
checkpoint_interval = 100000000
)",
                     phi, strain, warmup, extra);
}

}  // namespace

TEST(PlainRuns, FiveSingleRateSlRunsGivePhiS0NearTheJammingPoint) {
  const std::string dir = dir_of("plain_sl");
  for (double phi : {0.85, 0.86, 0.87, 0.88, 0.89}) run(sl_config(phi, 0.15, 0.05), fmt::format("{}/sl_{}.h5", dir, phi));
  AnalysisOptions o;
  o.fit.bootstrap = 0;
  const FitReport r = read_and_analyze({dir}, o);
  ASSERT_EQ(r.files.size(), 5u);
  ASSERT_EQ(r.per_mu.size(), 1u);
  for (const auto& x : r.solid_excluded) ADD_FAILURE() << "excluded phi " << x.phi << ": " << x.reason;
  ASSERT_TRUE(r.per_mu[0].phi_S) << (r.solid.failure ? *r.solid.failure : "no phi_S");
  EXPECT_GT(r.per_mu[0].phi_S->error, 0.0);  // the free-exponent fit: a value with an error bar
  // The paper's exponents (beta = 1, zeta = 1/2): five points determine phi_S(0) well.
  ASSERT_FALSE(r.solid_fixed.failure) << *r.solid_fixed.failure;
  ASSERT_EQ(r.solid_fixed.per_mu.size(), 1u);
  const Estimate phi_S = r.solid_fixed.per_mu[0].phi_S;
  EXPECT_GT(phi_S.error, 0.0);
  EXPECT_LT(phi_S.error, 0.005);
  std::printf("phi_S(0) = %.4f +- %.4f (beta = 1); free exponents %.4f +- %.4f\n", phi_S.value, phi_S.error,
              r.per_mu[0].phi_S->value, r.per_mu[0].phi_S->error);
  EXPECT_NEAR(phi_S.value, 0.84, 0.01) << "+- " << phi_S.error;
  EXPECT_FALSE(phi_S.at_edge) << phi_S.value << " +- " << phi_S.error;
}

TEST(PlainRuns, AnExplicitBranchInTheConfigIsRead) {
  const std::string dir = dir_of("plain_branch");
  run(sl_config(0.80, 0.02, 0.01, "branch = \"liquid\""), dir + "/liq.h5");
  const RunData d = read_run(dir + "/liq.h5");
  ASSERT_EQ(d.points.size(), 1u);
  EXPECT_EQ(d.points[0].branch, Branch::liquid);
  h5md::Reader f(dir + "/liq.h5");  // Z is the coordination number without rattlers (docs/MODEL.md 6)
  EXPECT_EQ(d.points[0].Z.value, f.attrs("summary").at("Z_nonrattler_mean"));
  EXPECT_NE(d.points[0].Z.value, f.attrs("summary").at("Z_mean"));
}

TEST(PlainRuns, ARunShorterThanItsWarmupHasNoMeasuringWindow) {
  const std::string dir = dir_of("plain_short");
  const std::string path = dir + "/short.h5";
  run(sl_config(0.85, 0.01, 0.05), path);
  h5md::Reader f(path);
  const auto s = f.attrs("summary");
  EXPECT_EQ(s.count("S_mean"), 0u);
  ASSERT_EQ(s.count("no_measuring_window"), 1u);
  EXPECT_EQ(s.at("no_measuring_window"), 1.0);
  const RunSet set = read_run_set({dir});
  ASSERT_EQ(set.skipped.size(), 1u);
  EXPECT_NE(set.skipped[0].second.find("no measuring window"), std::string::npos) << set.skipped[0].second;
}
