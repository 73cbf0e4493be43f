// Determinism (issue: reliability): the same config and seed give bit-identical output files,
// provenance time stamp and measured speed aside, for the same thread count and (since the
// threaded sums follow the serial order) for any other.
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

// Dense enough for many contacts per particle (the threaded force loop splits them); a
// difference of one ulp would grow through chaos over the 300 steps and show.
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

// The threads split the rows at block boundaries and add every sum in the serial order
// (row_blocks.hpp), so another thread count gives the same file: every dataset, snapshot,
// series and checkpoint; only the recorded command line (--threads) and the thread count in
// the provenance may differ.
TEST(ThreadCounts, GiveBitIdenticalFiles) {
  const fs::path dir = setup("determinism_threads");
  const std::string one = run_in(dir / "t1", dir / "run.toml", 1);
  for (int threads : {2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    // (appended, not "t" + to_string: GCC 12 warns falsely on that, -Wrestrict, its bug 105329)
    std::string name = "t";
    name += std::to_string(threads);
    const std::string many = run_in(dir / name, dir / "run.toml", threads);
    IgnoreList ignore = call_attributes();
    ignore.insert("/parameters/provenance@threads");
    const std::vector<std::string> diffs = compare_files(one, many, ignore);
    EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << (diffs.empty() ? "" : diffs.front());
    h5md::Reader r1(one), rt(many);
    const auto f1 = r1.frame(-1), ft = rt.frame(-1);
    ASSERT_EQ(ft.step, f1.step);
    ASSERT_GT(f1.step, 0);
    EXPECT_EQ(ft.position, f1.position);
    EXPECT_EQ(ft.velocity, f1.velocity);
    EXPECT_EQ(r1.series("shear_stress").value, rt.series("shear_stress").value);
  }
}
