// Determinism (issue: reliability): the same config, seed and thread count give bit-identical
// output files, provenance time stamp and measured speed aside; different thread counts
// may change only the order of the force sums, so a short run agrees to round-off (or bit
// for bit: a deterministic reduction passes too; that the work is split is test_sim_threads').
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"
#include "file_compare.hpp"
#include "h5md.hpp"

using namespace granular;
using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

// Dense enough for many contacts per particle (the threaded force loop splits them), short
// enough that chaos has not yet amplified round-off beyond ~1e-9.
const char* kConfig = R"([system]
N = 400
phi = 0.86
seed = 21
[contact]
mu = 1.0
[protocol]
kind = "sllod"
shear_rate = 1e-3
steps = 300
warmup_strain = 0.0
[output]
series_interval = 10
snapshot_interval = 100
checkpoint_interval = 100
)";

fs::path setup(const std::string& name) {
  const fs::path dir = fs::path(RELIABILITY_WORK_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "run.toml") << kConfig;
  return dir;
}

// Runs in `cwd` with the output named out.h5 there, so the recorded command lines agree.
std::string run_in(const fs::path& cwd, const fs::path& config, int threads) {
  fs::create_directories(cwd);
  ChildOptions o;
  o.cwd = cwd.string();
  const ChildResult r = run_child({GRANULAR_EXE, "run", config.string(), "-o", "out.h5", "--threads",
                                   std::to_string(threads), "--quiet"}, o);
  EXPECT_TRUE(r.exited && r.status == 0) << r.describe();
  return (cwd / "out.h5").string();
}

double max_relative(const std::vector<double>& a, const std::vector<double>& b, double floor) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    m = std::max(m, std::fabs(a[k] - b[k]) / std::max(floor, std::max(std::fabs(a[k]), std::fabs(b[k]))));
  return m;
}

}  // namespace

class SameThreads : public ::testing::TestWithParam<int> {};

TEST_P(SameThreads, SameConfigSeedAndThreadsGiveBitIdenticalFiles) {
  const int threads = GetParam();
  const fs::path dir = setup("determinism_" + std::to_string(threads));
  const std::string a = run_in(dir / "a", dir / "run.toml", threads);
  const std::string b = run_in(dir / "b", dir / "run.toml", threads);
  const auto diffs = compare_files(a, b, timing_attributes());
  EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << (diffs.empty() ? "" : diffs.front());
  // The comparison is able to fail: a different seed is a different file.
  std::ofstream(dir / "other.toml") << std::string(kConfig).replace(std::string(kConfig).find("seed = 21"), 9, "seed = 22");
  const std::string c = run_in(dir / "c", dir / "other.toml", threads);
  EXPECT_FALSE(compare_files(a, c, timing_attributes()).empty());
}

INSTANTIATE_TEST_SUITE_P(Threads, SameThreads, ::testing::Values(1, 2, 3));

TEST(ThreadCounts, AgreeWithinRoundOffOverAShortRun) {
  const fs::path dir = setup("determinism_threads");
  const std::string one = run_in(dir / "t1", dir / "run.toml", 1);
  h5md::Reader r1(one);
  const auto f1 = r1.frame(-1);
  for (int threads : {2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    // (appended, not "t" + to_string: GCC 12 warns falsely on that, -Wrestrict, its bug 105329)
    std::string name = "t";
    name += std::to_string(threads);
    h5md::Reader rt(run_in(dir / name, dir / "run.toml", threads));
    const auto ft = rt.frame(-1);
    ASSERT_EQ(ft.step, f1.step);
    // Positions of order L ~ 20: round-off of the sums, grown over 300 steps, stays tiny.
    EXPECT_LT(max_relative(ft.position, f1.position, 1.0), 1e-10);
    EXPECT_LT(max_relative(ft.velocity, f1.velocity, 1e-6), 1e-6);
    EXPECT_LT(max_relative(ft.angular_velocity, f1.angular_velocity, 1e-6), 1e-6);
    for (const char* name : {"shear_stress", "pressure", "coordination_number", "elastic_energy"}) {
      const auto s1 = r1.series(name), st = rt.series(name);
      ASSERT_EQ(s1.value.size(), st.value.size());
      double scale = 0;
      for (double v : s1.value) scale = std::max(scale, std::fabs(v));
      EXPECT_LT(max_relative(st.value, s1.value, scale), 1e-8) << name;
    }
  }
}
