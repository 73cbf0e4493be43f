// Kill safety of `granular run` (issue: reliability): SIGKILL at seeded random moments, then
// the file must open, hold exactly the committed frames and series rows, and the resumed run
// must end bit for bit like the uninterrupted one. SIGTERM/SIGINT: checkpoint and exit 3.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "child_process.hpp"
#include "committed_prefix.hpp"
#include "file_compare.hpp"
#include "h5md.hpp"
#include "hold.hpp"
#include "kill_harness.hpp"

using namespace granular::reliability;
namespace fs = std::filesystem;

namespace {

// N = 128, a few thousand steps, a commit every 100 steps: many commits to be killed in.
const char* kConfig = R"([system]
N = 128
phi = 0.84
seed = 5
[contact]
mu = 0.5
[protocol]
kind = "sllod"
shear_rate = 2e-3
steps = 4000
warmup_strain = 0.0
[output]
series_interval = 20
snapshot_interval = 500
checkpoint_interval = 100
)";

struct RunFixture {
  fs::path dir;
  std::string config, reference;
  // `snapshot_interval`: the config's 500, or another (0: the first and last frame only).
  explicit RunFixture(const std::string& name, long snapshot_interval = 500) {
    dir = fs::path(RELIABILITY_WORK_DIR) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    config = (dir / "run.toml").string();
    std::string text = kConfig;
    const std::string key = "snapshot_interval = 500";
    text.replace(text.find(key), key.size(), "snapshot_interval = " + std::to_string(snapshot_interval));
    std::ofstream(config) << text;
    reference = (dir / "reference.h5").string();
  }
  std::vector<std::string> run_args(const std::string& out) const {
    return {GRANULAR_EXE, "run", config, "-o", out, "--threads", "1", "--quiet"};
  }
};

}  // namespace

// Snapshots held in memory until the next commit (docs/FORMAT.md, "Commits") must not change
// what a kill leaves: the harness runs with snapshots between commits (20 < 100), sparser
// than commits (500) and off (0).
class KillSafety : public ::testing::TestWithParam<long> {};

TEST_P(KillSafety, RunKilledAtSeededRandomMomentsResumesBitForBit) {
  RunFixture f("kill_run_snap" + std::to_string(GetParam()), GetParam());
  // The reference counts its commits: the kill points are drawn among them.
  const long commits = count_commits(f.run_args(f.reference), {}, f.dir / "hold");
  ASSERT_GT(commits, 10) << "the run commits every checkpoint_interval steps";

  const std::string out = (f.dir / "killed.h5").string();
  KillPlan plan;
  plan.argv = f.run_args(out);
  plan.options.log = (f.dir / "killed.log").string();
  plan.commits = commits;
  plan.hold_dir = f.dir / "hold";
  plan.kills = 14;
  plan.seed = kill_seed(20261213);
  std::cout << "kill seed " << plan.seed << " (GRANULAR_KILL_SEED replays it), " << commits
            << " commits in the uninterrupted run\n";

  std::int64_t last_step = -1;
  int chains = 0, files_checked = 0, empty = 0;
  auto after_kill = [&](int) {
    const Committed c = expect_committed_prefix(out, f.reference);
    if (c.step < 0) {
      ++empty;
      EXPECT_LT(last_step, 0) << "a file with committed work disappeared";
    } else {
      ++files_checked;
    }
    EXPECT_GE(c.step, last_step) << "a kill lost committed work";
    last_step = c.step;
  };
  auto after_finish = [&]() {
    const auto diffs = compare_files(f.reference, out, call_attributes());
    EXPECT_TRUE(diffs.empty()) << "chain " << chains << ": resumed run differs from the uninterrupted one, first: "
                               << (diffs.empty() ? "" : diffs.front());
    EXPECT_FALSE(fs::exists(out + ".tmp")) << "a finished run left its commit file behind";
    ++chains;
    fs::remove(out);
    last_step = -1;
  };
  const auto events = run_kill_chain(plan, after_kill, after_finish);
  int kills = 0;
  for (const auto& e : events) {
    kills += e.killed;
    if (e.commit < 0) continue;  // the final resume
    std::cout << (e.killed ? "killed at commit " : "ran to its end before commit ") << e.commit
              << (e.before_rename ? " (before its rename)\n" : "\n");
  }
  std::cout << kills << " kill points, " << files_checked << " files checked, " << empty
            << " kills before the first commit, " << chains << " chains resumed to the end\n";
  EXPECT_GE(kills, plan.kills);
  EXPECT_GE(chains, 1);
  EXPECT_GT(files_checked, 0);
}

INSTANTIATE_TEST_SUITE_P(Snapshots, KillSafety, ::testing::Values(500L, 20L, 0L),
                         [](const auto& p) { return "every" + std::to_string(p.param); });

// SIGTERM, SIGINT and SIGHUP (a closed terminal) finish the current step, write a checkpoint
// and exit with status 3; the run resumes from exactly that step and ends like the
// uninterrupted run. The run is held at its first commit (step 0, before any step) until its
// stop handler has run, so the signal lands mid-run on any machine; the run stops at the end
// of its first stretch (step 20, a series row), where no interval commit falls: the
// checkpoint there is the stop's own.
class StopSignal : public ::testing::TestWithParam<int> {};

TEST_P(StopSignal, WritesCheckpointExitsThreeAndResumesBitForBit) {
  const int sig = GetParam();
  RunFixture f(std::string("stop_") + (sig == SIGTERM ? "term" : sig == SIGINT ? "int" : "hup"));
  ASSERT_EQ(run_child(f.run_args(f.reference)).status, 0);
  const std::string out = (f.dir / "stopped.h5").string();
  const Hold hold(f.dir / "hold");
  ChildOptions o;
  o.log = (f.dir / "stopped.log").string();
  hold.arm(o, 1);
  ChildResult r;
  {
    std::vector<std::string> loud = f.run_args(out);
    loud.pop_back();  // without --quiet: the stop message is checked
    Child child(loud, o);
    ASSERT_TRUE(hold.wait_held(child)) << "the run ended before its first commit: " << read_text(o.log);
    child.signal(sig);
    const bool handled = hold.wait_signalled(hold.held().front());
    hold.release();
    r = child.wait_for(std::chrono::seconds(60));
    ASSERT_TRUE(handled) << "the held run never handled the signal";
  }
  const Committed c = expect_committed_prefix(out, f.reference);
  EXPECT_FALSE(c.completed) << "the stop must end the run before its last step";
  EXPECT_TRUE(r.exited) << r.describe();
  EXPECT_EQ(r.status, 3) << r.describe();
  // The flag is read after each stretch of steps (RunDriver::end_of_step), the first ending at
  // the first series row, step 20 (checkpoint_interval 100): the stop's checkpoint is there,
  // and the message names it.
  EXPECT_EQ(c.step, 20);
  EXPECT_NE(read_text(o.log).find("stopped by signal at step 20; checkpoint written"), std::string::npos)
      << read_text(o.log);
  const ChildResult resumed = run_child(f.run_args(out));
  EXPECT_EQ(resumed.status, 0) << resumed.describe();
  const auto diffs = compare_files(f.reference, out, call_attributes());
  EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << (diffs.empty() ? "" : diffs.front());
  // A completed run is skipped: the file is not replaced (same inode: every commit renames a
  // new file over it) and not changed.
  const auto inode = [&] { struct stat st {}; ::stat(out.c_str(), &st); return st.st_ino; };
  const auto ino_before = inode();
  const std::string bytes_before = read_text(out);
  EXPECT_EQ(run_child(f.run_args(out)).status, 0);
  EXPECT_EQ(inode(), ino_before);
  EXPECT_EQ(read_text(out), bytes_before);
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignal, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const auto& info) {
                           return std::string(info.param == SIGTERM ? "SIGTERM" : info.param == SIGINT ? "SIGINT" : "SIGHUP");
                         });
