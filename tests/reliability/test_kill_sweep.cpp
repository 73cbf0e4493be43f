// Kill safety of `granular sweep` (issue: reliability): the sweep and its runs are SIGKILLed
// at seeded random moments (the whole job, or only the coordinating process, whose runs then
// get SIGTERM and checkpoint). After every kill each run's file must open and hold exactly
// its committed frames, series rows and per-rate results, and the manifest must parse; the
// resumed sweep must end with every file bit for bit equal to the uninterrupted sweep's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "committed_prefix.hpp"
#include "file_compare.hpp"
#include "kill_harness.hpp"

using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

// A hysteresis sweep over 8 rates (10^-2 down to 10^-2.3 and back), short windows.
const char* kBase = R"([system]
N = 128
phi = 0.84
seed = 9
[protocol]
kind = "sweep"
rate_max = 1e-2
rate_min = 0.005011872336272722
wait_strain = 0.02
measure_strain = 0.05
[output]
series_interval = 10
checkpoint_interval = 100
)";

const char* kPlan = R"(base = "run.toml"
[grid]
"contact.mu" = [0.5, 1.0]
)";

std::vector<std::string> h5_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(KillSafety, SweepKilledAtSeededRandomMomentsResumesBitForBit) {
  const fs::path dir = fs::path(RELIABILITY_WORK_DIR) / "kill_sweep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "run.toml") << kBase;
  std::ofstream(dir / "plan.toml") << kPlan;
  const std::string plan = (dir / "plan.toml").string();
  const fs::path ref = dir / "reference", out = dir / "killed";
  auto args = [&](const fs::path& d) {
    return std::vector<std::string>{GRANULAR_EXE, "sweep", plan, "-o", d.string(), "--jobs", "2", "--threads", "1"};
  };
  ChildOptions quiet;
  quiet.log = (dir / "sweep.log").string();
  // The reference counts the commits of both runs: the kill points are drawn among them.
  const long commits = count_commits(args(ref), quiet, dir / "hold");
  const auto names = h5_files(ref);
  ASSERT_EQ(names.size(), 2u) << "one file per run of the plan\n" << read_text(quiet.log);
  ASSERT_GT(commits, 10);

  KillPlan kp;
  kp.argv = args(out);
  kp.options = quiet;
  kp.commits = commits;
  kp.hold_dir = dir / "hold";
  kp.kills = 8;
  kp.alternate_parent_only = true;
  kp.seed = kill_seed(20261214);
  // With --jobs 2 the k-th commit is the two runs' k-th together; how far the other run has
  // got then is the scheduler's, the checks below hold for any.
  std::cout << "kill seed " << kp.seed << " (GRANULAR_KILL_SEED replays it), " << commits
            << " commits in the uninterrupted sweep\n";
  std::map<std::string, std::int64_t> last;
  int files_checked = 0, chains = 0, rates_seen = 0;
  auto after_kill = [&](int) {
    if (fs::exists(out / "sweep.json")) {
      std::ifstream in(out / "sweep.json");
      nlohmann::json manifest;
      EXPECT_NO_THROW(manifest = nlohmann::json::parse(in)) << "the manifest must always parse";
      EXPECT_TRUE(manifest.is_null() || manifest.contains("runs")) << "the manifest lists the runs";
    }
    for (const auto& n : names) {
      const Committed c = expect_committed_prefix((out / n).string(), (ref / n).string());
      if (c.step >= 0) ++files_checked;
      rates_seen += int(c.rates);
      EXPECT_GE(c.step, last.count(n) ? last[n] : -1) << n << ": a kill lost committed work";
      last[n] = c.step;
    }
  };
  auto after_finish = [&]() {
    for (const auto& n : names) {
      const auto diffs = compare_files((ref / n).string(), (out / n).string(), call_attributes());
      EXPECT_TRUE(diffs.empty()) << n << ": resumed sweep differs, first: " << (diffs.empty() ? "" : diffs.front());
    }
    ++chains;
    fs::remove_all(out);
    last.clear();
  };
  const auto events = run_kill_chain(kp, after_kill, after_finish);
  int kills = 0;
  for (const auto& e : events) {
    kills += e.killed;
    if (e.commit < 0) continue;  // the final resume
    std::cout << (e.killed ? "killed at commit " : "ran to its end before commit ") << e.commit
              << (e.before_rename ? " (before its rename)\n" : "\n");
  }
  std::cout << kills << " kill points, " << files_checked << " run files checked (" << rates_seen
            << " per-rate rows), " << chains << " chains resumed to the end\n";
  EXPECT_GE(kills, kp.kills);
  EXPECT_GE(chains, 1);
}
