// Commits that cost their own size (issue 27, docs/FORMAT.md "Commits"): the writer appends
// in place to a spare one commit behind and exchanges it with the file, so the file a reader
// or a SIGKILL sees is always a whole commit. Counted, not timed: how many commits copied the
// whole file, what a kill at each stage of a commit leaves, and that an open reader's file
// is never written under it.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "h5md.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kN = 64;

h5md::FileHeader header() {
  h5md::FileHeader h;
  h.config_toml = "[system]\nN = 64\n";
  h.provenance = {{"version", "test"}};
  h.run_numbers = {{"N", double(kN)}};
  h.box_length = 10.0;
  for (std::size_t i = 0; i < kN; ++i) {
    h.particles.diameter.push_back(1.0 + 0.4 * double(i % 2));
    h.particles.mass.push_back(1.0);
    h.particles.species.push_back(std::int64_t(i % 2));
    h.particles.id.push_back(std::int64_t(i));
  }
  h.series = {{"shear_stress", "k_n/sigma_0"}, {"pressure", "k_n/sigma_0"}};
  return h;
}

// Frame k's values are a function of k alone, so a read-back is checked against them.
h5md::Frame frame(std::int64_t k) {
  h5md::Frame f;
  f.step = 100 * k;
  f.time = 0.5 * double(k);
  f.strain = 1e-3 * double(k);
  f.shear_rate = 1e-4;
  f.lees_edwards_offset = 0.01 * double(k);
  for (std::size_t i = 0; i < kN; ++i) {
    f.position.insert(f.position.end(), {double(i) * 0.1 + 1e-3 * double(k), 0.5 + 0.1 * double(i)});
    f.velocity.insert(f.velocity.end(), {1e-3 * double(k), -1e-3 * double(i)});
    f.angular_velocity.push_back(1e-4 * double(k * std::int64_t(i)));
  }
  return f;
}

// Commit k: a series row, a frame and a checkpoint of the same shape each time.
void add_commit(h5md::Writer& w, std::int64_t k, bool with_checkpoint = true) {
  w.add_series(100 * k, 0.5 * double(k), {double(k), -double(k)});
  w.add_frame(frame(k));
  h5md::Checkpoint c;
  c.real["x"] = std::vector<double>(kN, double(k));
  c.integer["list_partner"] = std::vector<std::int64_t>(4 * kN, k);
  c.scalar["step"] = double(100 * k);
  c.text["format"] = h5md::kCheckpointFormat;
  if (with_checkpoint) w.set_checkpoint(std::move(c));
  w.commit();
}

// The file holds exactly commits 0..count-1.
void expect_commits(const std::string& path, std::int64_t count) {
  h5md::Reader r(path);
  ASSERT_EQ(r.frame_count(), std::size_t(count)) << path;
  for (std::int64_t k = 0; k < count; ++k) {
    const h5md::Frame got = r.frame(long(k)), want = frame(k);
    EXPECT_EQ(got.step, want.step);
    EXPECT_EQ(got.position, want.position) << "frame " << k;
    EXPECT_EQ(got.angular_velocity, want.angular_velocity) << "frame " << k;
  }
  const h5md::Series s = r.series("pressure");
  ASSERT_EQ(s.value.size(), std::size_t(count));
  for (std::int64_t k = 0; k < count; ++k) EXPECT_EQ(s.value[std::size_t(k)], -double(k));
  const h5md::Checkpoint c = r.checkpoint();
  EXPECT_EQ(c.scalar.at("step"), double(100 * (count - 1)));
  EXPECT_EQ(c.real.at("x"), std::vector<double>(kN, double(count - 1)));
}

int shell(const std::string& cmd) { return std::system(cmd.c_str()); }

}  // namespace

// Bytes the file grows by per commit from commit 10 to commit `commits`.
double growth_per_commit(const std::string& path, std::int64_t commits, bool with_checkpoint, std::size_t* copies) {
  fs::remove(path);
  h5md::Writer w(path, header());
  std::uintmax_t size10 = 0;
  for (std::int64_t k = 0; k < commits; ++k) {
    add_commit(w, k, with_checkpoint || k == 0);
    if (k == 9) size10 = fs::file_size(path);
  }
  *copies = w.full_copies();
  return double(fs::file_size(path) - size10) / double(commits - 10);
}

// Frame k costs frame 1's work: after the first commit no commit copies the file, and the
// file grows by a frame per commit, not by a checkpoint too (rewritten where it lies).
TEST(Commits, FrameKCostsItsOwnSizeNotTheFileSoFar) {
  const std::string path = ::testing::TempDir() + "/cost.h5";
  std::size_t copies = 0, copies_bare = 0;
  const double with = growth_per_commit(path, 200, true, &copies);
  const double bare = growth_per_commit(path + ".bare.h5", 200, false, &copies_bare);
  // Commit 0 creates the file, commit 1 makes the spare from it: every later one appends.
  EXPECT_EQ(copies, 1u);
  const double checkpoint_bytes = double(kN) * sizeof(double) + 4.0 * double(kN) * sizeof(std::int64_t);
  EXPECT_LT(with - bare, 0.25 * checkpoint_bytes) << "bytes per commit " << with << " with a checkpoint, " << bare
                                                  << " without";
  expect_commits(path, 200);
}

// SIGKILL at every stage of the create, the first copy and an in-place commit: the file
// opens in the toolkit's reader, h5dump and h5py with every commit up to the last, and a
// resume continues it to the same file an uninterrupted writer makes.
class KillAtStage : public ::testing::TestWithParam<std::tuple<int, const char*>> {};

namespace {
const char* g_kill_stage = nullptr;
int g_kill_commit = -1, g_commits_seen = 0;
void kill_hook(const char* stage) {
  if (std::strcmp(stage, "begin") == 0) ++g_commits_seen;
  if (g_commits_seen - 1 == g_kill_commit && std::strcmp(stage, g_kill_stage) == 0) ::raise(SIGKILL);
}
}  // namespace

TEST_P(KillAtStage, LeavesTheLastCommitAndResumes) {
  const auto [kill_commit, kill_stage] = GetParam();
  const std::string path = ::testing::TempDir() + "/kill_" + std::to_string(kill_commit) + "_" + kill_stage + ".h5";
  fs::remove(path);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    g_kill_stage = kill_stage;
    g_kill_commit = kill_commit;
    h5md::Writer::commit_stage_hook = kill_hook;
    h5md::Writer w(path, header());
    for (std::int64_t k = 0; k < 6; ++k) add_commit(w, k);
    ::_exit(0);  // not reached: the hook kills commit kill_commit
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child was not killed at " << kill_stage;
  // Up to "synced" the commit has not replaced the file; from "exchanged" on it has.
  const std::string stage = kill_stage;
  const bool replaced = stage == "exchanged" || stage == "done";
  const std::int64_t held = kill_commit + (replaced ? 1 : 0);
  if (held == 0) {
    EXPECT_FALSE(fs::exists(path)) << "a file before the first commit";
    return;
  }
  expect_commits(path, held);
  EXPECT_EQ(shell("h5dump -H '" + path + "' > /dev/null 2>&1"), 0) << "h5dump cannot open " << path;
  EXPECT_EQ(shell("/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                  "assert f['particles/all/position/value'].shape[0] == int(sys.argv[2]); "
                  "f['particles/all/position/value'][...]; f['observables/pressure/value'][...]\" '" +
                  path + "' " + std::to_string(held)),
            0)
      << "h5py cannot read " << path;
  {
    h5md::Writer w(path);
    EXPECT_FALSE(fs::exists(path + ".tmp")) << "a stale spare survived the resume";
    for (std::int64_t k = held; k < 6; ++k) add_commit(w, k);
  }
  expect_commits(path, 6);
  EXPECT_FALSE(fs::exists(path + ".tmp")) << "the spare outlived its writer";
}

INSTANTIATE_TEST_SUITE_P(Stages, KillAtStage,
                         ::testing::Combine(::testing::Values(0, 1, 3),
                                            ::testing::Values("begin", "caught_up", "appended", "synced",
                                                              "exchanged", "done")),
                         [](const auto& info) {
                           return "commit" + std::to_string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
                         });

// A reader that holds the file open across two commits keeps reading the commit it opened:
// the spare it becomes after the next exchange is copied afresh, never written under it.
// HDF5's own locking is off in this program (ctest sets HDF5_USE_FILE_LOCKING=FALSE), so
// the writer's own check of the shared flock that a reader's HDF5 takes is what protects it.
TEST(Commits, AnOpenReadersFileIsNeverWrittenUnderIt) {
  const char* locking = std::getenv("HDF5_USE_FILE_LOCKING");
  ASSERT_TRUE(locking && std::string(locking) == "FALSE") << "run with HDF5_USE_FILE_LOCKING=FALSE (ctest sets it)";
  const std::string path = ::testing::TempDir() + "/reader.h5";
  fs::remove(path);
  h5md::Writer w(path, header());
  for (std::int64_t k = 0; k < 3; ++k) add_commit(w, k);
  int ready[2], go[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(go), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int fd = ::open(path.c_str(), O_RDONLY);  // the shared lock HDF5 takes when it locks
    if (fd < 0 || ::flock(fd, LOCK_SH) != 0) ::_exit(3);
    h5md::Reader r(path);
    char c = 1;
    if (::write(ready[1], &c, 1) != 1 || ::read(go[0], &c, 1) != 1) ::_exit(2);
    ::_exit(r.frame_count() == 3 && r.frame(-1).position == frame(2).position ? 0 : 1);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  struct stat opened {};
  ASSERT_EQ(::stat(path.c_str(), &opened), 0);
  const std::size_t copies = w.full_copies();
  add_commit(w, 3);  // the reader's file becomes the spare
  add_commit(w, 4);  // ... which must not be appended to in place
  EXPECT_EQ(w.full_copies(), copies + 1) << "the spare a reader holds was not copied afresh";
  for (const std::string& name : {path, path + ".tmp"}) {
    struct stat now {};
    if (::stat(name.c_str(), &now) != 0) continue;
    if (now.st_ino != opened.st_ino) continue;
    EXPECT_EQ(now.st_size, opened.st_size) << name << ": the reader's file was written under it";
    EXPECT_EQ(now.st_mtim.tv_nsec, opened.st_mtim.tv_nsec) << name << ": the reader's file was written under it";
  }
  ASSERT_EQ(::write(go[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the reader saw another commit than it opened";
  expect_commits(path, 5);
}
